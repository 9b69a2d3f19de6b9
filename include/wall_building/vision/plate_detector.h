/**
 * @file plate_detector.h
 * @brief Colour brick detection (paper Alg. 2, Sec. 5.3): white plates segmented with Table 1,
 *        closing, contours (simple chain), every contour point undistorted with the OCam model and
 *        rotated to the world in one step, intersected with the plate plane, convex hull; a whole
 *        plate is accepted by its minimal rectangle, a plate cut by the image border (below
 *        u_max_height) by a U of the right size.  Brick type from the colour around the plate;
 *        ORANGE (no Table 1 row) from its three-plate layout.
 */
#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wall_building/render/ocam_model.h"
#include "wall_building/vision/brick_colour.h"
#include "wall_building/vision/types.h"

namespace wall_building
{
namespace vision
{
/// The layer of a plate from the colour image (plates on the UGV pillars, 0.6-0.8 m, Sec. 5.2):
/// the silhouette of a k-brick stack's side faces towards the nadir (src/vision/plate_layer.cpp).
struct PlateHeightParams
{
  bool enabled = true;
  int max_layers = 4;          ///< [bricks] highest stack considered (UGV pillars: 4 x 0.2 m)
  double min_offset = 1.0;     ///< [m] plates nearer the nadir stay on layer 1: a 0.2 m side face
                               ///< projects to < 0.05 m there, under 2 px (parallax < 0.17 m)
  double step = 0.02;          ///< [m] sample step along the lines (at least half a pixel)
  double edge_margin = 0.01;   ///< [m] band edges left out beyond half a pixel (blur, plate size)
  int min_band_samples = 3;    ///< a band with fewer samples (and no ground) is too narrow to tell
  int min_ground_px = 2;       ///< ground pixels in a band (beyond its blurred edges) that end the
                               ///< stack below it: a side face there would hide the ground
  double side_fraction = 0.8;  ///< the brick's colour in this share of a band: its side face goes on
  int ground_min_s = 40;       ///< ground = not a brick colour, HSV S >= this (sand S 102; grey
                               ///< structures S < 30)
  int ground_min_v = 90;       ///< and V >= this (sand V ~200 lit, the dark grey legs ~50, whose
                               ///< sensor noise reaches S 40-60 at that V)
  double other_margin = 0.05;  ///< [m] the brick's colour within this of another brick's silhouette
                               ///< (from its plate, any stack height) is that brick's, not a side face
};
struct PlateParams
{
  ColourTable colours;
  int close_px = 3;              ///< [px] closing kernel
  double plate_height = 0.206;   ///< [m] above ground: brick 0.2 (paper) + 6 mm plate
  double plate_width = 0.15;     ///< [m] across the brick (all types)
  double min_length = 0.12;      ///< [m] accepted minimal-rectangle length (plates 0.19-0.30 m)
  double max_length = 0.38;      ///< [m]
  double min_width = 0.09;       ///< [m]
  double max_width = 0.21;       ///< [m]
  double u_tol = 0.04;           ///< [m] U-shape size tolerance
  double u_max_height = 1.5;     ///< [m] U shapes only closer than this (Alg. 2)
  double perp_tol = 0.2;         ///< [rad]
  int border_px = 2;             ///< [px] contour points this close to the image edge are "at border"
  int min_area_px = 12;          ///< [px] smaller white blobs are noise
  double colour_step = 0.04;     ///< [m] grid step of the colour samples around a plate
  double colour_radius = 0.20;   ///< [m] half size of the sampled window
  int min_colour_samples = 3;    ///< fewest samples of one colour to type a brick
  double orange_spacing = 0.805; ///< [m] between ORANGE plates (arena constants)
  PlateHeightParams height;      ///< plate layer from the side face's colour (UGV pillars)
};

/// A white plate before typing.
struct Plate
{
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< [m] world
  double heading = 0;  ///< [rad]
  double length = 0, width = 0;  ///< [m] minimal rectangle (0 for U shapes)
  int layer = 1;       ///< bricks below the plate's top (1: a brick on the ground; 0: not observable,
                       ///< not reported)
  Outline outline = Outline::WHOLE;
  uint8_t colour = TYPE_UNKNOWN;
  bool axis_known = true;  ///< heading is the brick's axis (false: a nearly square plate whose
                           ///< brick colour did not tell which axis is the long one)
};

class PlateDetector
{
public:
  PlateDetector(const render::OcamModel& model, const PlateParams& p);

  void setParams(const PlateParams& p)
  {
    p_ = p;
  }
  const PlateParams& params() const
  {
    return p_;
  }
  const render::OcamModel& model() const
  {
    return model_;
  }

  /// Bricks in `bgr` (CV_8UC3 of the model size) seen from `world_T_cam` with the ground at
  /// ground_z.  `wanted` = one type (grasping) or TYPE_UNKNOWN (all types, scanning).  Positions
  /// are brick centres (z = ground_z + 0.1 on layer 1, higher on a stack).  `plates` (optional)
  /// receives every accepted plate.  `roi` (optional): only that part of the image is searched.
  void detect(const cv::Mat& bgr, const Eigen::Isometry3d& world_T_cam, double ground_z, uint8_t wanted,
              std::vector<Detection>& out, std::vector<Plate>* plates = nullptr, const cv::Rect* roi = nullptr);
  /// Image rectangle [px] around a square of half side `half` [m] centred at world point `c`
  /// (horizontal), seen from world_T_cam; false when part of it is not in front of the lens.
  bool regionOf(const Eigen::Isometry3d& world_T_cam, const Eigen::Vector3d& c, double half, cv::Rect& roi) const;

  /// Closed white mask of the last frame (debug image).
  const cv::Mat& mask() const
  {
    return mask_;
  }

private:
  bool findPlate(const std::vector<cv::Point>& contour, const Eigen::Isometry3d& T, double plane_z, bool low,
                 Plate& out);
  /// Colour counts per type of samples on the brick top around `c` (window axes along heading);
  /// far[t][k]: samples of type t beyond the brick's half width along axis k (0 heading, 1 across).
  void colourAround(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector2d& c, double heading,
                    double z, int counts[5], int far[5][2]);
  /// Layer (1 = a brick on the ground) of a plate of `type` found on the layer-1 plane z0, from
  /// the silhouette of a stack's side faces towards the nadir (src/vision/plate_layer.cpp): the
  /// brick's centre lies `centre_offset` [m] along pl.heading from the plate, `half_length` [m]
  /// its half length.  0: the height is not observable (not confirmed by the ground beyond it).
  int layerFromSilhouette(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& cam,
                          const Plate& pl, uint8_t type, double plane_z, double centre_offset, double half_length);
  enum SampleClass
  {
    SAMPLE_OTHER = 0,   ///< another brick's colour, white, grey or dark, out of view
    SAMPLE_GROUND = 1,  ///< saturated, not a brick colour (sand)
    SAMPLE_OWN = 2,     ///< the colour of `type`
  };
  /// What the colour image shows at world point p (SampleClass).
  /// True when x (plane z0) lies on the top of another plate's brick of `type` (others_).
  bool ownColourOfAnother(const Eigen::Vector2d& x, uint8_t type) const;
  /// `pixel` (optional): row * cols + col of the pixel, -1 out of view.
  int sampleClass(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& p, uint8_t type,
                  int* pixel = nullptr) const;
  /// A nearly square plate (RED) turned to the brick's long axis (`far` of colourAround).
  void orientPlate(Plate& q, const int far[5][2]) const;
  /// The brick type around a plate (TYPE_UNKNOWN: too few coloured samples).
  int typeAround(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Plate& pl, double top_z, int counts[5],
                 int far[5][2]);
  uint8_t sampleType(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& p);
  /// 1 when the closed white mask is white around world point w, 0 when not, -1 out of view.
  int whiteAt(const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& w) const;
  /// ORANGE bricks from the layout of their three plates (src/vision/plate_orange.cpp).
  void orangeBricks(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& cam,
                    const std::vector<Plate>& plates, double ground_z, bool grasp, std::vector<Detection>& out);
  /// ORANGE brick of an orange plate from the colour continuing beyond it (middle or end plate).
  bool orangeByColour(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Plate& pl, double top_z, Detection& d);

  render::OcamModel model_;
  PlateParams p_;
  cv::Mat mask_, kernel_;
  cv::Rect roi_;                  ///< searched part of the last image
  std::vector<uint8_t> in_lens_;  ///< 1 where a pixel is well inside the lens circle
  double plate_len_ = 0;          ///< [m] plate length of the wanted type (U shapes), 0 unknown
  const std::vector<Plate>* others_ = nullptr;  ///< typed plates of this frame (layer test), on z0
  Eigen::Vector2d self_ = Eigen::Vector2d::Constant(NAN);  ///< centre of the plate under the layer test
  struct LayerView
  {
    Eigen::Vector2d N = Eigen::Vector2d::Zero();  ///< camera x, y [m]
    double H = 0, z0 = 0, ground = 0;            ///< camera z, layer-1 plate plane, ground [m]
  } view_;                                       ///< of the layer test under way
};

}  // namespace vision
}  // namespace wall_building

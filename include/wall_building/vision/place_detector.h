/**
 * @file place_detector.h
 * @brief Place detection (paper Sec. 7.1, Fig. 17-18): an automatically created mask removes the
 *        carried brick and the UAV leg, the wall is thresholded, closed against the tiled top and
 *        eroded to remove the acrylic wings; the place is the leftmost free spot of the active
 *        layer at the carried brick's length, measured from the leftmost border of the wall
 *        region.  "Left" is the image's left (the planner aligns the wall with the image's wider
 *        axis, Sec. 7.1).
 */
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "wall_building/vision/depth_detectors.h"

namespace wall_building
{
namespace vision
{
struct PlaceParams
{
  double above_ground = 1.0;  ///< [m] wall threshold (as Sec. 5.2)
  int close_px = 5;           ///< [px] closing against the tiled top
  int erode_px = 3;           ///< [px] erosion removing the wings
  double wall_height = 1.7;   ///< [m] channel floor above ground (layer 1 base)
  double layer_height = 0.2;  ///< [m] brick height (layer 2 base = wall_height + this)
  double occupied_margin = 0.1;  ///< [m] surface this far above the layer base is a brick
  double floor_quantile = 0.2;   ///< lower quantile of the wall's altitudes: its lowest surface
  double end_gap = 0.05;      ///< [m] gap left at the channel end and between bricks (arena slots)
  double bin = 0.05;          ///< [m] along-channel bins
  double mask_range = 0.8;    ///< [m] automatic mask: depth nearer than this right after a grasp
  int mask_frames = 5;        ///< frames accumulated into the mask
};

struct PlaceResult
{
  bool wall = false;              ///< a wall region was found
  bool left_end_visible = false;  ///< false: move left to see the channel's end
  bool spot = false;              ///< a free spot was found
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] world: centre of the brick's bottom at the spot
  Eigen::Vector3d left_end = Eigen::Vector3d::Zero();  ///< [m] leftmost wall point
  double heading = 0;             ///< [rad] channel axis, pointing right in the image
};

/// The automatic mask of the carried brick and legs (reduced resolution, 0 = removed).
class PlaceMask
{
public:
  void reset()
  {
    frames_ = 0;
    mask_.release();
  }
  /// Adds the near pixels of `reduced` [m] while fewer than `frames` frames were seen.
  void update(const cv::Mat& reduced, double range, int frames);
  const cv::Mat& mask() const
  {
    return mask_;
  }
  bool ready(int frames) const
  {
    return frames_ >= frames;
  }

private:
  cv::Mat mask_;
  int frames_ = 0;
};

/// Leftmost free spot of `layer` (1, 2) for a brick of `length` [m] on the wall in frame `f`.
PlaceResult detectPlace(const ReducedGeometry& geo, const DepthFrame& f, const PlaceParams& p, int layer, double length,
                        cv::Mat* binary = nullptr);

}  // namespace vision
}  // namespace wall_building

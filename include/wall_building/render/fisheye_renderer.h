/**
 * @file fisheye_renderer.h
 * @brief Colour image of the box scene through an OCamCalib fish-eye (ROS-free): per-pixel rays
 *        precomputed from cam2world, per box a screen rectangle from its projected outline
 *        (world2cam), a ray/box slab test inside it, flat shading by face normal and material,
 *        a textured sand ground, sensor noise and a brightness gain.  Black beyond the lens
 *        circle (fov/2 off the axis).
 */
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wall_building/render/ground_texture.h"
#include "wall_building/render/ocam_model.h"
#include "wall_building/render/scene.h"

namespace wall_building
{
namespace render
{
struct FisheyeParams
{
  Colour sky{ 150, 160, 170 };           ///< BGR of rays that miss everything
  GroundTextureParams ground;             ///< sand colour and texture
  Eigen::Vector3d sun_dir{ 0.3, 0.2, 0.93 };  ///< towards the sun, world (normalised on use)
  double ambient = 0.55;                  ///< [-] share of light reaching faces facing away
  double wing_alpha = 0.15;               ///< [-] opacity of transparent boxes
  double noise_sigma = 3.0;               ///< [grey levels] per-pixel sensor noise (0 = off)
  double brightness = 1.0;                ///< [-] gain of the whole image (per-trial exposure)
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Not thread-safe: one renderer per thread (it keeps per-frame buffers).
class FisheyeRenderer
{
public:
  FisheyeRenderer(const OcamModel& model, const FisheyeParams& p, uint64_t seed);

  /// Renders into `bgr`, which must be CV_8UC3 of the model's image size (it may wrap a
  /// message buffer).  `world_T_cam` is the optical frame's pose in the world.
  void render(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& bgr);

  /// Pixels whose ray can hit `box`, per row r0..r1 the columns lo[r - r0]..hi[r - r0].
  struct Spans
  {
    int r0 = 0, r1 = -1;
    std::vector<int> lo, hi;
    void full(int w, int h);
  };
  /// Every pixel whose ray can hit `box` lies in `spans` (false: no pixel does).
  bool boxSpans(const Box& box, const Eigen::Isometry3d& cam_T_world, Spans& spans) const;
  /// Bounding rectangle of boxSpans.
  bool boxRect(const Box& box, const Eigen::Isometry3d& cam_T_world, cv::Rect& rect) const;

  /// Testing aid: test every box against every pixel (no rectangles).
  void setExhaustive(bool on)
  {
    exhaustive_ = on;
  }
  /// How often the cached image of the own UAV's parts was built (testing aid).
  int selfCacheBuilds() const
  {
    return self_builds_;
  }
  bool inLens(int row, int col) const
  {
    return mask_[size_t(row) * w_ + col] != 0;
  }
  const OcamModel& model() const
  {
    return model_;
  }

private:
  /// A box prepared for ray tests: camera ray -> box frame, slab bounds relative to the camera,
  /// nearest possible ray length, face colours (outside 0-5, inside 6-11).
  struct BoxRay
  {
    Eigen::Matrix3f M;
    float lo[3], hi[3];
    float t_min;
    float face[12][3];     ///< BGR, exposure gain included
    uint8_t face8[12][3];
  };
  BoxRay boxRay(const Box& box, const Eigen::Isometry3d& cam_T_world, bool transparent) const;
  /// Ray (ex, ey, ez) (camera frame, unit) against the box: ray length t [m] and face index of
  /// the nearest hit.
  static bool hit(const BoxRay& b, float ex, float ey, float ez, float& t, int& face);
  void groundDistance(const Scene& scene, const Eigen::Isometry3d& world_T_cam);
  void drawBackground(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& bgr);
  void drawSelf(const Scene& scene, const Eigen::Isometry3d& cam_T_world, cv::Mat& bgr);
  void drawBox(const Box& box, const Eigen::Isometry3d& cam_T_world, const Spans& spans, cv::Mat& bgr,
               bool transparent);
  float shade(const Eigen::Vector3d& normal_world) const;

  OcamModel model_;
  FisheyeParams p_;
  int w_, h_;
  std::vector<float> rx_, ry_, rz_;  ///< unit ray of every pixel, optical frame
  std::vector<uint8_t> mask_;        ///< 1 inside the lens circle
  std::vector<uint8_t> mask3_;       ///< mask_ per colour byte
  std::vector<std::array<uint8_t, 3>> sand_lut_;  ///< BGR of (fine texel / 4, coarse texel / 16)
  std::vector<float> tbuf_;          ///< ray length of the nearest surface [m]
  std::vector<float> tground_;       ///< ray length to the ground [m] (inf: sky)
  std::vector<float> row_x_, row_y_;           ///< ground point [m] of the pixels of a row
  std::vector<int> row_fine_, row_coarse_;     ///< their texel indices
  std::vector<std::pair<double, size_t>> order_;  ///< opaque boxes by distance
  Spans spans_;
  mutable std::vector<Eigen::Vector2d> scratch_pts_;
  mutable std::vector<int> scratch_ends_;
  std::vector<double> self_key_;     ///< camera-frame poses of the cached own-UAV parts
  struct SelfPixel
  {
    uint32_t index;  ///< pixel row * width + col
    float t;         ///< ray length [m]
    uint16_t code;   ///< 12 part + face
  };
  std::vector<SelfPixel> self_px_;   ///< the pixels the own UAV's parts cover
  int self_builds_ = 0;
  std::vector<int8_t> noise_;        ///< pre-drawn sensor noise
  GroundTexture texture_;
  std::mt19937_64 rng_;
  Eigen::Vector3d sun_;
  float shade_norm_;
  bool exhaustive_ = false;
};

}  // namespace render
}  // namespace wall_building

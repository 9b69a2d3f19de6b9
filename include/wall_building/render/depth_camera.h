/**
 * @file depth_camera.h
 * @brief The simulated RealSense D435 depth stream (ROS-free): ideal pinhole render, transparent
 *        acrylic wings seen only part of the time (paper Sec. 7.1: "rather randomly visible on
 *        depth measurements"), then the stereo artefacts of DepthNoise; output in millimetres.
 */
#pragma once

#include <cstdint>

#include "wall_building/render/depth_noise.h"
#include "wall_building/render/depth_renderer.h"

namespace wall_building
{
namespace render
{
class DepthCameraSim
{
public:
  /// @param wing_visible_prob probability [0, 1] that a transparent box is seen in a frame
  ///        (drawn per box and frame)
  DepthCameraSim(const PinholeIntrinsics& k, const DepthNoiseParams& noise, double wing_visible_prob, uint64_t seed);

  /// Renders the scene seen from `world_T_cam` (optical frame) into `out_mm` (CV_16UC1 of the
  /// image size, may wrap a message buffer): depth [mm], 0 = invalid.
  void render(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& out_mm);

  /// Ideal inverse depth [1/m] of the last frame (after the wing draw, before the noise).
  const cv::Mat& inverseDepth() const
  {
    return inv_depth_;
  }
  const DepthNoise& noise() const
  {
    return noise_;
  }

private:
  PinholeDepthRenderer renderer_;
  DepthNoise noise_;
  double wing_prob_;
  cv::Mat inv_depth_;
  std::vector<uint8_t> skip_;
};

}  // namespace render
}  // namespace wall_building

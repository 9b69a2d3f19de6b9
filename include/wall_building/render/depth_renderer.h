/**
 * @file depth_renderer.h
 * @brief Pinhole z-buffer renderer of the box scene (ROS-free): half-space rasterisation of every
 *        front face, 1/z interpolated exactly from the face plane, near-plane clipping.
 *
 * Camera frame: optical (x right, y down, z forward); pixel (u, v) has its centre at (u, v) and
 * sees the ray ((u - cx) / fx, (v - cy) / fy, 1).  Depth is the z-depth along the optical axis
 * (as a RealSense publishes), not the ray length.
 */
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wall_building/render/scene.h"

namespace wall_building
{
namespace render
{
struct PinholeIntrinsics
{
  int width = 0, height = 0;          ///< [px]
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< [px]
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

class PinholeDepthRenderer
{
public:
  /// @param near near clipping plane [m] (> 0, below the camera's minimum range)
  /// @param far boxes entirely farther than this [m] are not drawn (the ground always is)
  PinholeDepthRenderer(const PinholeIntrinsics& k, double near = 0.01, double far = 50.0);

  /// Renders inverse depth 1/z [1/m] (0 = no surface) into `inv_depth` (CV_32FC1, allocated to
  /// the image size).  `skip`, when given, has one flag per scene box: non-zero = not drawn.
  /// `world_T_cam` is the optical frame's pose in the world.
  void render(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& inv_depth,
              const std::vector<uint8_t>* skip = nullptr) const;

  const PinholeIntrinsics& intrinsics() const
  {
    return k_;
  }

private:
  void drawGround(const Eigen::Isometry3d& cam_T_world, double cam_height, cv::Mat& buf) const;
  void drawBox(const Box& box, const Eigen::Isometry3d& cam_T_world, cv::Mat& buf) const;
  /// Rasterises the convex polygon `poly` (camera frame, all z >= near, n vertices) lying in the
  /// plane n . X = k.
  void drawPolygon(const Eigen::Vector3d* poly, int n, const Eigen::Vector3d& normal, double k, cv::Mat& buf) const;

  PinholeIntrinsics k_;
  double near_, far_;
  Eigen::Vector3d side_normals_[4];  ///< inward normals of the four frustum side planes
};

}  // namespace render
}  // namespace wall_building

/**
 * @file depth.h
 * @brief Depth pre-processing of paper Sec. 5.2: 8 x 8 minimum-valid reduction, altitude of every
 *        reduced pixel with eq. (5), ground (UAV altitude) from the altitude histogram.
 */
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace wall_building
{
namespace vision
{
/// Pinhole intrinsics of the depth image [px] (full resolution).
struct DepthIntrinsics
{
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  /// False when a value is unusable (K = 0, non-finite, size <= 0).
  bool valid() const;
};

/// DepthIntrinsics of any pinhole model with width, height, fx, fy, cx, cy (e.g. the renderer's
/// render::PinholeIntrinsics in the benchmarks and tests).
template <class Pinhole>
DepthIntrinsics depthIntrinsicsOf(const Pinhole& k)
{
  DepthIntrinsics v;
  v.width = k.width;
  v.height = k.height;
  v.fx = k.fx;
  v.fy = k.fy;
  v.cx = k.cx;
  v.cy = k.cy;
  return v;
}

/// Minimum valid (> 0) value of every block x block sub-image (paper: 848 x 480 -> 106 x 60).
/// `depth` is CV_16UC1 [mm] or CV_32FC1 [m] (NaN and <= 0 invalid); `out` CV_32FC1 [m], 0 = no
/// valid value in the block.  The size must be a multiple of `block`.
void reduceMinValid(const cv::Mat& depth, int block, cv::Mat& out);

/// Ray geometry of the reduced image: one ray (x/z, y/z, 1) per reduced pixel through the centre
/// of its block.
class ReducedGeometry
{
public:
  ReducedGeometry() = default;
  ReducedGeometry(const DepthIntrinsics& k, int block);

  int cols() const
  {
    return cols_;
  }
  int rows() const
  {
    return rows_;
  }
  int block() const
  {
    return block_;
  }

  /// Eq. (5): world altitude p_z = d * R_z . [x', y', 1] + r of every reduced pixel [m] with only
  /// the z row `Rz` of R = R(B->W) R(S->B) and r the camera's world z; NaN where d = 0.
  void altitudes(const cv::Mat& reduced, const Eigen::Vector3d& Rz, double r, cv::Mat& z_world) const;

  /// Ray (x', y', 1) (optical frame, z = 1) of sub-pixel position (col, row) of the reduced image.
  Eigen::Vector3d ray(double col, double row) const;

  /// Intersection (world x, y) of the ray of reduced (col, row) with the plane z = plane_z; false
  /// when the ray does not reach it.
  bool onPlane(double col, double row, const Eigen::Isometry3d& world_T_cam, double plane_z, Eigen::Vector2d& xy) const;

private:
  DepthIntrinsics k_;
  int block_ = 8, cols_ = 0, rows_ = 0;
  std::vector<float> rx_, ry_;  ///< per reduced column / row
};

struct GroundParams
{
  int min_pixels = 1000;        ///< paper: "more than 1000 px have a larger or equal measurement"
  double bin = 0.02;            ///< [m] histogram bin
  double max_range = 12.0;      ///< [m] histogram extent
  double altimeter_above = 3.5; ///< [m] above this the altimeter is combined (paper Sec. 5.2)
  double altimeter_weight = 0.5;///< [-] its weight in the combination
};

struct GroundEstimate
{
  bool valid = false;
  double camera_height = NAN;  ///< [m] camera above ground
  double ground_z = NAN;       ///< [m] world z of the ground
  int valid_pixels = 0;
};

/// Refinement of the ground below the histogram's bin and without the reduced image's bias (the
/// minimum of each 8 x 8 block lies ~1 noise sigma too near the camera: ~1 cm at 0.6 m, 8 cm at
/// 2 m): the mean shift (flat kernel of half width `window` [m]) of the world z of every `stride`-th
/// full-resolution pixel, from `ground_z0` (estimateGround's) to the nearest mode.  Bricks stand
/// 0.2 m above the ground and are not in the kernel.  NaN when fewer than `min_samples` pixels lie
/// within the window.  Depth as reduceMinValid's; T = world_T_camera (optical frame).
double fineGroundZ(const cv::Mat& depth, const DepthIntrinsics& k, const Eigen::Isometry3d& T, double ground_z0,
                   double window = 0.06, int iterations = 5, int stride = 4, int min_samples = 200);

/// UAV (camera) altitude from the histogram of `cam_z - z_world`: the value for which more than
/// min_pixels pixels measure larger or equal; above altimeter_above combined with
/// `altimeter_height` [m] (NaN: none).
GroundEstimate estimateGround(const cv::Mat& z_world, double cam_z, const GroundParams& p,
                              double altimeter_height = NAN);

}  // namespace vision
}  // namespace wall_building

/**
 * @file ocam_model.h
 * @brief Scaramuzza's omnidirectional camera model (OCamCalib toolbox, Scaramuzza et al. 2006;
 *        the "Ocam toolbox" of paper Sec. 5.3), ROS-free.
 *
 * Conventions (as OCamCalib's C functions cam2world / world2cam): image points are (row, col) in
 * pixels with the centre of pixel (0, 0) at (0, 0); (xc, yc) is the distortion centre as
 * (row, col); the affine part maps the sensor plane to the image as
 * [row - xc, col - yc]^T = [[c, d], [e, 1]] [x, y]^T.  cam2world: z = pol(r) = sum pol[i] r^i
 * of the sensor-plane radius r; world2cam: rho = invpol(theta) = sum invpol[i] theta^i with
 * theta = atan(z / sqrt(x^2 + y^2)).  In the OCam frame x points along the rows (down), y along
 * the columns (right) and the camera looks along -z.
 *
 * This class speaks the ROS optical frame (x right, y down, z forward):
 * x_opt = y_ocam, y_opt = x_ocam, z_opt = -z_ocam.
 */
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace wall_building
{
namespace render
{
struct OcamParams
{
  std::vector<double> pol;     ///< cam2world polynomial, pol[0] < 0 [px]
  std::vector<double> invpol;  ///< world2cam polynomial; empty = fit it (fitInverse)
  double xc = 0, yc = 0;       ///< distortion centre (row, col) [px]
  double c = 1, d = 0, e = 0;  ///< affine parameters
  int width = 0, height = 0;   ///< image size [px]
  double fov_deg = 185.0;      ///< full field of view [deg]: pixels beyond fov/2 off the axis are black
};

class OcamModel
{
public:
  /// Validates `p` (throws std::invalid_argument naming the bad field) and fits invpol when empty.
  explicit OcamModel(const OcamParams& p);

  const OcamParams& params() const
  {
    return p_;
  }

  /// Unit ray (optical frame) of image point (row, col).
  Eigen::Vector3d pixelToRay(double row, double col) const;

  /// Image point (row, col) of optical-frame point `p`; false (outputs untouched) when the point
  /// is at the origin or more than fov/2 off the optical axis.
  bool rayToPixel(const Eigen::Vector3d& p, double& row, double& col) const;

  /// As rayToPixel without the field-of-view check (world2cam extrapolates beyond it); false only
  /// for the optical axis' backward direction.
  bool project(const Eigen::Vector3d& p, double& row, double& col) const;

  /// Half the field of view [rad].
  double maxAngle() const
  {
    return max_angle_;
  }

  /// Angle [rad] between the optical axis and the ray of image point (row, col).
  double offAxisAngle(double row, double col) const;

  /// Largest round-trip error [px] |world2cam(cam2world(m)) - m| over a grid of pixels (step
  /// `step` px) inside the field of view.
  double roundTripError(int step = 4) const;

  /// world2cam polynomial fitted to pol by least squares on the theta range of the image (as
  /// OCamCalib's findinvpoly): the lowest degree whose largest error is below `tol` px (at most
  /// `max_degree`).  Throws std::runtime_error when pol is not monotonic over the image.
  static std::vector<double> fitInverse(const OcamParams& p, double tol = 0.01, int max_degree = 20);

  /// The distortion model name and the D vector a CameraInfo carries for this model:
  /// D = [xc, yc, c, d, e, n_pol, pol..., n_invpol, invpol...].
  static const char* distortionModelName()
  {
    return "ocamcalib";
  }
  std::vector<double> toVector() const;
  /// Inverse of toVector (width, height and fov are not in D); throws std::invalid_argument.
  static OcamParams fromVector(const std::vector<double>& D, int width, int height, double fov_deg);

private:
  double theta(double r) const;  ///< theta of sensor radius r (OCam convention)
  OcamParams p_;
  double max_angle_;  ///< fov/2 [rad]
};

}  // namespace render
}  // namespace wall_building

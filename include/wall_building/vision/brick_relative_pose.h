/**
 * @file brick_relative_pose.h
 * @brief The UAV pose in the frame of the brick it approaches (paper Sec. 6.2): the heading
 *        ambiguity rule of eq. (6) and the position of eq. (7), for the BRICK estimator.
 *
 * Brick frame O: origin at the brick centre, +x along the brick's long axis (heading eta_b, chosen
 * by eq. (6) from the last one), z up.  Eq. (7) as printed rotates by R(eta_b); the rotation from
 * world to O is R(eta_b)^T, which is what is used (the printed sign convention differs).
 */
#pragma once

#include <vector>

#include <Eigen/Core>

#include "wall_building/vision/types.h"

namespace wall_building
{
namespace vision
{
class BrickRelativePose
{
public:
  /// Eq. (6): eta_new or eta_new + pi, whichever is nearer the last heading (the first one is
  /// taken as is).  Returns the chosen heading in (-pi, pi].
  double selectHeading(double eta_new);

  /// Eq. (7): UAV position `uav_world` [m] in the frame of a brick at `brick_world` with heading
  /// eta (from selectHeading).
  static Eigen::Vector3d relative(const Eigen::Vector3d& uav_world, const Eigen::Vector3d& brick_world, double eta);

  /// The detection of `dets` (of `type`, or any type if TYPE_UNKNOWN) nearest the last tracked
  /// brick (or, before the first, nearest `uav_xy`, and seen by the colour camera: a depth-only
  /// detection, colour unknown, never starts a track, and continues one only within `gate` of
  /// where the colour camera last saw it); -1 when none is within `gate` [m] of the last one.
  int track(const std::vector<Detection>& dets, uint8_t type, const Eigen::Vector2d& uav_xy, double gate);

  void reset()
  {
    have_ = false;
  }
  bool tracking() const
  {
    return have_;
  }
  const Eigen::Vector3d& brick() const
  {
    return brick_;
  }

private:
  bool have_ = false, have_heading_ = false;
  double eta_ = 0;
  Eigen::Vector3d brick_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d anchor_ = Eigen::Vector2d::Zero();  ///< where the colour camera last saw it
};

}  // namespace vision
}  // namespace wall_building

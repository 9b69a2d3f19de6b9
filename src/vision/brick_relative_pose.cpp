#include "wall_building/vision/brick_relative_pose.h"

#include <cmath>

namespace wall_building
{
namespace vision
{
double BrickRelativePose::selectHeading(double eta_new)
{
  eta_new = wrapPi(eta_new);
  if (have_heading_)
  {
    // <a - b>: absolute angle difference in [0, pi].
    const double d0 = std::abs(wrapPi(eta_ - eta_new)), d1 = std::abs(wrapPi(eta_ - eta_new - M_PI));
    if (!(d0 < d1))
      eta_new = wrapPi(eta_new + M_PI);
  }
  eta_ = eta_new;
  have_heading_ = true;
  return eta_;
}

Eigen::Vector3d BrickRelativePose::relative(const Eigen::Vector3d& r, const Eigen::Vector3d& b, double eta)
{
  const double c = std::cos(eta), s = std::sin(eta);
  const Eigen::Vector3d d = r - b;
  return Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
}

int BrickRelativePose::track(const std::vector<Detection>& dets, uint8_t type, const Eigen::Vector2d& uav_xy, double gate)
{
  const Eigen::Vector2d ref = have_ ? Eigen::Vector2d(brick_.head<2>()) : uav_xy;
  int best = -1;
  double bd = have_ ? gate : INFINITY;
  for (size_t i = 0; i < dets.size(); ++i)
  {
    if (type != TYPE_UNKNOWN && dets[i].type != type)
      continue;
    // The depth camera sees no colour: its detections of the wanted size may be other bricks of
    // a packed stack (full trial seed 33: uav1 aligned with a dozen such "BLUE" bricks around a
    // taken one).  They keep a track going (the colour fails close to the brick), never start one.
    if (!have_ && dets[i].source == SOURCE_DEPTH)
      continue;
    // ... and only near where the colour camera last saw it: step by step (each within the gate
    // of the last) they would walk the track along the stack (full trial seed 33, session 10:
    // "alignment broken: 0.3-1.4 m off the brick", 12 times, 6 grasps abandoned).
    if (dets[i].source == SOURCE_DEPTH && (dets[i].position.head<2>() - anchor_).norm() >= gate)
      continue;
    const double d = (dets[i].position.head<2>() - ref).norm();
    if (d < bd)
    {
      bd = d;
      best = int(i);
    }
  }
  if (best >= 0)
  {
    if (!have_)
      have_heading_ = false;
    have_ = true;
    brick_ = dets[best].position;
    if (dets[best].source != SOURCE_DEPTH)
      anchor_ = brick_.head<2>();
  }
  return best;
}

}  // namespace vision
}  // namespace wall_building

// Scenes and runs shared by the place-detection gtests (test_vision_place*.cpp): the PLACE request,
// a channel's base block, placed bricks, one PLACE frame per yaw.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "vision_test_util.h"
#include "wall_building/render/depth_camera.h"
#include "wall_building/vision/pipeline.h"

namespace wall_building
{
namespace vision
{
namespace test
{
namespace place_util
{
using namespace wall_building::render::test;
namespace rd = wall_building::render;
namespace vn = wall_building::vision;

/// PLACE, layer 1, a RED brick carried, with or without the mapped channel heading [rad].
inline vn::ModeRequest placeRequest(bool has_heading, double heading)
{
  vn::ModeRequest m;
  m.mode = vn::Mode::PLACE;
  m.layer = 1;
  m.carried = vn::TYPE_RED;
  m.has_heading = has_heading;
  m.heading = heading;
  return m;
}

inline Eigen::Vector2d dirOf(double h)
{
  return Eigen::Vector2d(std::cos(h), std::sin(h));
}

/// The D435's optical frame in the world for the body at `body` [m] facing `yaw` [rad], level:
/// the mount of config/uav_frames.yaml (rgbd: xyz [0.23, -0.23, -0.08], rpy [-3.0175508,
/// 0.1230985, 0.0076542], R = Rz Ry Rx), which tilts the camera toward the body centre both
/// along and across body x.
inline Eigen::Isometry3d d435OnBody(const Eigen::Vector3d& body, double yaw)
{
  Eigen::Isometry3d B = Eigen::Isometry3d::Identity(), M = Eigen::Isometry3d::Identity();
  B.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  B.translation() = body;
  M.linear() = (Eigen::AngleAxisd(0.0076542, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.1230985, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(-3.0175508, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  M.translation() = Eigen::Vector3d(0.23, -0.23, -0.08);
  return B * M;
}

/// A channel's base block (4 m x 0.3 m x 1.7 m) starting at `start` with heading `h`.
inline rd::Body block(const std::string& name, const Eigen::Vector2d& start, double h)
{
  const Eigen::Vector2d c = start + 2.0 * dirOf(h);
  return body(uint8_t(rd::BodyType::UAV_WALL), name, { c.x(), c.y(), 0.85 }, { 4.0, 0.3, 1.7 }, h);
}

/// A RED brick in layer 1 of that channel, its centre `along` [m] from the start.
inline rd::Body placed(const Eigen::Vector2d& start, double h, double along)
{
  const Eigen::Vector2d c = start + along * dirOf(h);
  return brick(rd::BodyType::BRICK_RED, { c.x(), c.y(), 1.8 }, h);
}

/// The channel with two RED bricks in layer 1, 0.166-0.466 m and 0.521-0.821 m along it (the ROS
/// trial's wall, seed 31, t = 219 s).
inline std::vector<rd::Body> twoBrickWall(const Eigen::Vector2d& start, double h)
{
  return { block("this", start, h), placed(start, h, 0.316), placed(start, h, 0.671) };
}

inline double wrap(double a)
{
  return std::remainder(a, 2.0 * M_PI);
}

/// The pipeline's parameters; `strict`: place.strict_unseen.
inline vn::PipelineParams params(bool strict)
{
  vn::PipelineParams pp;
  pp.place.strict_unseen = strict;
  return pp;
}

struct PlaceRun
{
  std::vector<vn::PlaceResult> results;
};

/// PLACE frames of a RED brick on layer 1; camera 1.6 m above the channel floor over `above`,
/// image x at yaw[i] (one frame each).
inline PlaceRun place(const rd::Scene& s, const Eigen::Vector2d& above, const std::vector<double>& yaws, bool has_heading,
                       double heading, bool noise = false, uint64_t seed = 1, bool strict = false)
{
  rd::DepthNoiseParams np;
  np.noise = noise;
  rd::DepthCameraSim sim(d435(), np, 0.0, seed);
  vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), params(strict));
  pipe.setMode(placeRequest(has_heading, heading));
  cv::Mat mm(480, 848, CV_16UC1);
  PlaceRun r;
  for (size_t i = 0; i < yaws.size(); ++i)
  {
    const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(above.x(), above.y(), 3.3), yaws[i]);
    sim.render(s, T, mm);
    r.results.push_back(pipe.processDepth(mm, T, 0.1 * double(i)).place);
  }
  return r;
}

}  // namespace place_util
}  // namespace test
}  // namespace vision
}  // namespace wall_building

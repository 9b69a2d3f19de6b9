/**
 * @file render_test_util.h
 * @brief Shared by the renderer gtests: default camera models, scene helpers and a brute-force
 *        reference ray caster (every pixel against every box) to compare the renderers with.
 */
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "wall_building/render/depth_renderer.h"
#include "wall_building/render/ocam_model.h"
#include "wall_building/render/scene.h"

namespace wall_building
{
namespace render
{
namespace test
{
/// D435 at 848 x 480 as in config/cameras.yaml.
inline PinholeIntrinsics d435()
{
  PinholeIntrinsics k;
  k.width = 848;
  k.height = 480;
  k.fx = k.fy = 424.0;
  k.cx = 424.0;
  k.cy = 240.0;
  return k;
}

/// The CTU mvBlueFOX 752 x 480 fish-eye calibration (config/bluefox_ocam.yaml), invpol fitted.
inline OcamParams bluefox()
{
  OcamParams p;
  p.pol = { -259.5395, 0.0, 1.626945e-3, -2.328091e-6, 6.601777e-9 };
  p.xc = 229.581672;
  p.yc = 364.430465;
  p.c = 1.000314;
  p.d = -0.000012;
  p.e = -0.000158;
  p.width = 752;
  p.height = 480;
  p.fov_deg = 185.0;
  return p;
}

/// Camera looking straight down (optical z = world -z, image x = world x) at `pos`.
inline Eigen::Isometry3d downCamera(const Eigen::Vector3d& pos, double yaw = 0.0)
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  T.translation() = pos;
  return T;
}

inline Body body(uint8_t type, const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                 double yaw = 0.0)
{
  Body b;
  b.name = name;
  b.type = type;
  b.position = centre;
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  b.size = size;
  return b;
}

inline Body brick(BodyType t, const Eigen::Vector3d& centre, double yaw = 0.0)
{
  const double len = t == BodyType::BRICK_RED ? 0.3 : t == BodyType::BRICK_GREEN ? 0.6 : t == BodyType::BRICK_BLUE ? 1.2 : 1.8;
  return body(uint8_t(t), "brick", centre, Eigen::Vector3d(len, 0.2, 0.2), yaw);
}

/// Ray parameter of the nearest hit of origin o + t d (t > 0) with the box, or +inf.
inline double slab(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d)
{
  const Eigen::Vector3d lo = b.rotation.transpose() * (o - b.centre);
  const Eigen::Vector3d ld = b.rotation.transpose() * d;
  double tn = -INFINITY, tf = INFINITY;
  for (int a = 0; a < 3; ++a)
  {
    if (std::abs(ld(a)) < 1e-15)
    {
      if (std::abs(lo(a)) > b.half(a))
        return INFINITY;
      continue;
    }
    double t1 = (-b.half(a) - lo(a)) / ld(a), t2 = (b.half(a) - lo(a)) / ld(a);
    if (t1 > t2)
      std::swap(t1, t2);
    tn = std::max(tn, t1);
    tf = std::min(tf, t2);
  }
  if (tn > tf || tf <= 0)
    return INFINITY;
  return tn > 0 ? tn : tf;
}

/// Reference z-depth [m] (0 = nothing) of every pixel by ray casting; near plane as the renderer.
inline cv::Mat raycastDepth(const Scene& s, const PinholeIntrinsics& k, const Eigen::Isometry3d& world_T_cam,
                            double near = 0.01, const std::vector<uint8_t>* skip = nullptr)
{
  cv::Mat out(k.height, k.width, CV_32FC1, cv::Scalar(0));
  const Eigen::Vector3d o = world_T_cam.translation();
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
    {
      const Eigen::Vector3d d = world_T_cam.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double best = INFINITY;
      if (s.ground && o.z() > 0 && d.z() < 0)
        best = -o.z() / d.z();
      for (size_t i = 0; i < s.boxes.size(); ++i)
      {
        if (skip && (*skip)[i])
          continue;
        // Clip at the near plane: march from z = near (t along d equals the z-depth).
        const Eigen::Vector3d on = o + near * d;
        const double t = slab(s.boxes[i], on, d);
        if (std::isfinite(t))
          best = std::min(best, t + near);
      }
      out.at<float>(v, u) = std::isfinite(best) ? float(best) : 0.0f;
    }
  return out;
}

/// z-depth [m] from the renderer's inverse depth.
inline cv::Mat toDepth(const cv::Mat& inv)
{
  cv::Mat z(inv.size(), CV_32FC1);
  for (int v = 0; v < inv.rows; ++v)
    for (int u = 0; u < inv.cols; ++u)
    {
      const float iz = inv.at<float>(v, u);
      z.at<float>(v, u) = iz > 0 ? 1.0f / iz : 0.0f;
    }
  return z;
}

}  // namespace test
}  // namespace render
}  // namespace wall_building

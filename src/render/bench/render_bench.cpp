/**
 * @file render_bench.cpp
 * @brief Milliseconds per frame of the two simulated cameras on one core (scripts/bench/bench_render.py
 *        writes the scene file from the arena and the camera configs, runs this and records the figures).
 *
 * Usage: render_bench SCENE_FILE [frames] [--dump DIR]
 * Scene file, one record per line (units: m, rad, px):
 *   depth W H fx fy cx cy | noise subpixel baseline correlation_px dropout blob_px min max wing_prob
 *   ocam W H fov_deg xc yc c d e N pol[N] M invpol[M] | mount depth|fisheye x y z roll pitch yaw
 *   leg top_x top_y top_z foot_x foot_y foot_z | body type name x y z qx qy qz qw sx sy sz
 *   view label uav_name     (render the cameras of that UAV body)
 * Prints one line per view and a summary line "mean depth_ms D fisheye_ms F": CPU time of this
 * thread per frame (CLOCK_THREAD_CPUTIME_ID), so a busy machine does not inflate the figures.
 */
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "wall_building/render/depth_camera.h"
#include "wall_building/render/fisheye_renderer.h"

using namespace wall_building::render;

namespace
{
Eigen::Isometry3d mount(const double* v)
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = matrixFromRpy(v[3], v[4], v[5]);
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::cerr << "usage: render_bench SCENE_FILE [frames] [--dump DIR]\n";
    return 2;
  }
  const int frames = argc > 2 && argv[2][0] != '-' ? std::stoi(argv[2]) : 30;
  std::string dump;
  for (int i = 2; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--dump")
      dump = argv[i + 1];
  std::ifstream in(argv[1]);
  if (!in)
  {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 2;
  }
  PinholeIntrinsics k;
  DepthNoiseParams np;
  double wing_prob = 0.5;
  OcamParams op;
  std::map<std::string, Eigen::Isometry3d> mounts;
  SceneConfig cfg;
  std::vector<Body> bodies;
  std::vector<std::pair<std::string, std::string>> views;
  std::string line;
  while (std::getline(in, line))
  {
    std::istringstream s(line);
    std::string kind;
    s >> kind;
    if (kind == "depth")
      s >> k.width >> k.height >> k.fx >> k.fy >> k.cx >> k.cy;
    else if (kind == "noise")
      s >> np.subpixel >> np.baseline >> np.correlation_px >> np.dropout_fraction >> np.dropout_blob_px >>
          np.min_range >> np.max_range >> wing_prob;
    else if (kind == "ocam")
    {
      size_t n, m;
      s >> op.width >> op.height >> op.fov_deg >> op.xc >> op.yc >> op.c >> op.d >> op.e >> n;
      op.pol.resize(n);
      for (double& v : op.pol)
        s >> v;
      s >> m;
      op.invpol.resize(m);
      for (double& v : op.invpol)
        s >> v;
    }
    else if (kind == "mount")
    {
      std::string name;
      double v[6];
      s >> name >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5];
      mounts[name] = mount(v);
    }
    else if (kind == "leg")
    {
      Eigen::Vector3d a, b;
      s >> a.x() >> a.y() >> a.z() >> b.x() >> b.y() >> b.z();
      cfg.leg_tops.push_back(a);
      cfg.feet.push_back(b);
    }
    else if (kind == "body")
    {
      Body b;
      int type;
      double qx, qy, qz, qw;
      s >> type >> b.name >> b.position.x() >> b.position.y() >> b.position.z() >> qx >> qy >> qz >> qw >>
          b.size.x() >> b.size.y() >> b.size.z();
      b.type = uint8_t(type);
      b.orientation = Eigen::Quaterniond(qw, qx, qy, qz);
      bodies.push_back(b);
    }
    else if (kind == "view")
    {
      std::string label, uav;
      s >> label >> uav;
      views.emplace_back(label, uav);
    }
    if (!kind.empty() && kind[0] != '#' && s.fail())
    {
      std::cerr << "bad line: " << line << "\n";
      return 2;
    }
  }
  if (!mounts.count("depth") || !mounts.count("fisheye"))
  {
    std::cerr << "scene file needs 'mount depth' and 'mount fisheye'\n";
    return 2;
  }
  DepthCameraSim depth(k, np, wing_prob, 1);
  FisheyeParams fp;
  FisheyeRenderer fish(OcamModel(op), fp, 1);
  cv::Mat mm(k.height, k.width, CV_16UC1), bgr(op.height, op.width, CV_8UC3);
  auto cpu_ms = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  };
  double sum_d = 0, sum_f = 0;
  for (const auto& view : views)
  {
    const Body* self = nullptr;
    for (const Body& b : bodies)
      if (b.type == uint8_t(BodyType::UAV) && b.name == view.second)
        self = &b;
    if (!self)
    {
      std::cerr << "view " << view.first << ": no UAV body " << view.second << "\n";
      return 2;
    }
    Eigen::Isometry3d body_pose = Eigen::Isometry3d::Identity();
    body_pose.linear() = self->orientation.normalized().toRotationMatrix();
    body_pose.translation() = self->position;
    double td = 0, tf = 0;
    size_t boxes = 0;
    for (int f = 0; f < frames; ++f)
    {
      const double t0 = cpu_ms();
      const Scene scene = buildScene(bodies, view.second, cfg);
      depth.render(scene, body_pose * mounts["depth"], mm);
      const double t1 = cpu_ms();
      const Scene scene2 = buildScene(bodies, view.second, cfg);
      fish.render(scene2, body_pose * mounts["fisheye"], bgr);
      const double t2 = cpu_ms();
      td += t1 - t0;
      tf += t2 - t1;
      boxes = scene.boxes.size();
    }
    td /= frames;
    tf /= frames;
    sum_d += td;
    sum_f += tf;
    std::cout << "view " << view.first << " boxes " << boxes << " depth_ms " << td << " fisheye_ms " << tf << "\n";
    if (!dump.empty())
    {
      cv::Mat vis;
      mm.convertTo(vis, CV_8U, 255.0 / 10000.0);
      cv::imwrite(dump + "/" + view.first + "_depth.png", vis);
      cv::imwrite(dump + "/" + view.first + "_fisheye.png", bgr);
    }
  }
  if (views.empty())
  {
    std::cerr << "no views\n";
    return 2;
  }
  std::cout << "mean depth_ms " << sum_d / views.size() << " fisheye_ms " << sum_f / views.size() << "\n";
  return 0;
}

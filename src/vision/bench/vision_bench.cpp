/**
 * @file vision_bench.cpp
 * @brief Latency and accuracy of the detectors on rendered images with ground truth
 *        (scripts/bench/bench_detect.py writes the scene file, runs this, evaluates and records).
 *
 * Usage: vision_bench SCENE_FILE   (VB_DUMP=DIR/ writes the first colour image and depth mask of each view;
 *        VB_Z_ERROR=m gives the detectors camera poses m higher than rendered: an altitude estimate error;
 *        VB_NO_DEPTH_GROUND=1: GRASP's plate plane on ground_z, not on the depth camera's ground)
 * Scene file: the records of render_bench (depth, noise, ocam, mount, leg, body) plus
 *   view label uav_name mode colour layer carried repeats [heading]   (mode: scan | grasp | place;
 *                                         heading [rad]: PLACE, the mapped channel direction)
 * Output, one record per line:
 *   frame label rep depth_ms colour_ms            CPU time of this thread per detector call
 *   det label rep type x y z heading length weight source
 *   place label rep wall spot left_visible x y z left_x left_y heading complete
 *   gt label name type x y z heading visible      bricks (visible: every plate fully in the
 *                                                 colour image and unoccluded) and wall blocks
 *                                                 (visible: the top fully in the depth image)
 */
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "wall_building/render/depth_camera.h"
#include "wall_building/render/fisheye_renderer.h"
#include "wall_building/vision/pipeline.h"

using namespace wall_building;
using namespace wall_building::render;

namespace
{
struct View
{
  std::string label, uav, mode;
  int colour = 0, layer = 1, carried = 0, repeats = 1;
  bool has_heading = false;
  double heading = 0;
};

double cpuMs()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

Eigen::Isometry3d poseOf(const Body& b)
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = b.orientation.normalized().toRotationMatrix();
  T.translation() = b.position;
  return T;
}

/// Ray parameter of the nearest hit of o + t d with the box (inf: none).
double slab(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d)
{
  const Eigen::Vector3d lo = b.rotation.transpose() * (o - b.centre), ld = b.rotation.transpose() * d;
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
  return (tn > tf || tf <= 0) ? INFINITY : (tn > 0 ? tn : tf);
}

bool plateVisible(const Body& b, const Scene& scene, const OcamModel& m, const Eigen::Isometry3d& world_T_cam)
{
  const Eigen::Isometry3d T = poseOf(b), cam_T_world = world_T_cam.inverse();
  Box own;
  own.centre = b.position;
  own.rotation = T.linear();
  own.half = 0.5 * b.size + Eigen::Vector3d::Constant(0.02);
  for (const Plate& p : brickPlates(BodyType(b.type)))
    for (int k = 0; k < 4; ++k)
    {
      const Eigen::Vector3d corner = T * Eigen::Vector3d(p.offset + (k & 1 ? 0.5 : -0.5) * p.length,
                                                         (k & 2 ? 0.5 : -0.5) * p.width, 0.5 * b.size.z() + PLATE_THICKNESS);
      double row, col;
      if (!m.rayToPixel(cam_T_world * corner, row, col) || row < 3 || col < 3 || row > m.params().height - 4 ||
          col > m.params().width - 4)
        return false;
      const Eigen::Vector3d o = world_T_cam.translation(), d = corner - o;
      for (const Box& box : scene.boxes)
      {
        if (insideBox(own, box.centre) || box.material == Material::TRANSPARENT)
          continue;
        if (slab(box, o, d) < 0.995)
          return false;
      }
    }
  return true;
}

bool wallVisible(const Body& b, const PinholeIntrinsics& k, const Eigen::Isometry3d& world_T_cam)
{
  const Eigen::Isometry3d T = poseOf(b), cam_T_world = world_T_cam.inverse();
  for (int i = 0; i < 4; ++i)
  {
    const Eigen::Vector3d c = cam_T_world * (T * Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * b.size.x(),
                                                                 (i & 2 ? 0.5 : -0.5) * b.size.y(), 0.5 * b.size.z()));
    if (c.z() <= 0.1)
      return false;
    const double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
    if (u < 8 || v < 8 || u > k.width - 9 || v > k.height - 9)
      return false;
  }
  return true;
}

double yawOf(const Body& b)
{
  const Eigen::Vector3d x = b.orientation.normalized() * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::cerr << "usage: vision_bench SCENE_FILE\n";
    return 2;
  }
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
  std::vector<View> views;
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
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = matrixFromRpy(v[3], v[4], v[5]);
      T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      mounts[name] = T;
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
      View v;
      s >> v.label >> v.uav >> v.mode >> v.colour >> v.layer >> v.carried >> v.repeats;
      double h;
      if (!s.fail())
      {
        if (s >> h)
        {
          v.has_heading = true;
          v.heading = h;
        }
        else if (s.eof() && !s.bad())
          s.clear();  // no heading given
      }
      views.push_back(v);
    }
    if (!kind.empty() && kind[0] != '#' && s.fail())
    {
      std::cerr << "bad line: " << line << "\n";
      return 2;
    }
  }
  if (!mounts.count("depth") || !mounts.count("fisheye") || views.empty())
  {
    std::cerr << "scene file needs 'mount depth', 'mount fisheye' and views\n";
    return 2;
  }
  DepthCameraSim depth(k, np, wing_prob, 1);
  FisheyeRenderer fish(OcamModel(op), FisheyeParams(), 1);
  vision::PipelineParams pp;
  pp.plate_ground_from_depth = !getenv("VB_NO_DEPTH_GROUND");  // the plate plane on ground_z (the altitude estimate)
  vision::Pipeline pipe(vision::depthIntrinsicsOf(k), OcamModel(op), pp);
  cv::Mat mm(k.height, k.width, CV_16UC1), bgr(op.height, op.width, CV_8UC3);
  std::cout.precision(5);
  // VB_Z_ERROR [m]: the detectors get the camera poses this much higher than rendered (the UAV's
  // altitude estimate error; the truth and the detections stay in the true world frame otherwise).
  const double z_error = getenv("VB_Z_ERROR") ? std::atof(getenv("VB_Z_ERROR")) : 0.0;
  const auto est = [z_error](Eigen::Isometry3d T) {
    T.translation().z() += z_error;
    return T;
  };
  for (const View& v : views)
  {
    // The view's UAV: the body of that name.
    std::vector<Body> scene_bodies;
    const Body* self = nullptr;
    for (const Body& b : bodies)
      if (!(b.type == uint8_t(BodyType::UAV) && b.name == v.uav))
        scene_bodies.push_back(b);
      else
        self = &b;
    if (!self)
    {
      std::cerr << "view " << v.label << ": no UAV body " << v.uav << "\n";
      return 2;
    }
    scene_bodies.push_back(*self);
    const Eigen::Isometry3d body = poseOf(*self);
    const Eigen::Isometry3d Td = body * mounts["depth"], Tc = body * mounts["fisheye"];
    const Scene scene = buildScene(scene_bodies, v.uav, cfg);
    vision::ModeRequest req;
    req.mode = v.mode == "scan" ? vision::Mode::SCAN : v.mode == "grasp" ? vision::Mode::GRASP : vision::Mode::PLACE;
    req.colour = uint8_t(v.colour);
    req.layer = v.layer;
    req.carried = uint8_t(v.carried);
    req.has_heading = v.has_heading;
    req.heading = v.heading;
    pipe.setMode(vision::ModeRequest());
    pipe.setMode(req);
    for (const Body& b : scene_bodies)
    {
      if (b.type >= 1 && b.type <= 4)
        std::cout << "gt " << v.label << " " << b.name << " " << int(b.type) << " " << b.position.x() << " "
                  << b.position.y() << " " << b.position.z() << " " << yawOf(b) << " "
                  << plateVisible(b, scene, fish.model(), Tc) << "\n";
      else if (b.type == uint8_t(BodyType::UAV_WALL))
        std::cout << "gt " << v.label << " " << b.name << " 10 " << b.position.x() << " " << b.position.y() << " "
                  << b.position.z() + 0.5 * b.size.z() << " " << yawOf(b) << " " << wallVisible(b, k, Td) << "\n";
    }
    for (int rep = 0; rep < v.repeats; ++rep)
    {
      depth.render(scene, Td, mm);
      fish.render(scene, Tc, bgr);
      if (rep == 0 && getenv("VB_DUMP"))
      {
        cv::imwrite(std::string(getenv("VB_DUMP")) + v.label + ".png", bgr);
        cv::imwrite(std::string(getenv("VB_DUMP")) + v.label + "_mm.png", mm);  // 16-bit depth [mm]
      }
      const double t = rep * 0.05;
      const double t0 = cpuMs();
      cv::Mat dbg;
      const bool dump = rep == 0 && getenv("VB_DUMP");
      const vision::DepthResult dr = pipe.processDepth(mm, est(Td), t, Td.translation().z(), dump ? &dbg : nullptr);
      if (dump && !dbg.empty())
        cv::imwrite(std::string(getenv("VB_DUMP")) + v.label + "_depth.png", dbg);
      const double t1 = cpuMs();
      vision::ColourResult cr;
      if (req.mode != vision::Mode::PLACE)
        cr = pipe.processColour(bgr, est(Tc), t);
      const double t2 = cpuMs();
      std::cout << "frame " << v.label << " " << rep << " " << t1 - t0 << " " << t2 - t1 << "\n";
      if (getenv("VB_GROUND"))
        std::cerr << "ground " << v.label << " " << rep << " true_cam_z " << Td.translation().z() << " est_ground_z "
                  << dr.ground_estimate.ground_z - z_error << " plate_ground_z " << cr.plate_ground_z - z_error << "\n";
      for (const std::vector<vision::Detection>* list :
           std::initializer_list<const std::vector<vision::Detection>*>{ &dr.walls, &dr.bricks, &cr.bricks })
        for (const vision::Detection& d : *list)
          std::cout << "det " << v.label << " " << rep << " " << int(d.type) << " " << d.position.x() << " "
                    << d.position.y() << " " << d.position.z() << " " << d.heading << " " << d.length << " "
                    << d.weight << " " << int(d.source) << "\n";
      if (req.mode == vision::Mode::PLACE)
        std::cout << "place " << v.label << " " << rep << " " << dr.place.wall << " " << dr.place.spot << " "
                  << dr.place.left_end_visible << " " << dr.place.position.x() << " " << dr.place.position.y() << " "
                  << dr.place.position.z() << " " << dr.place.left_end.x() << " " << dr.place.left_end.y() << " "
                  << dr.place.heading << " " << dr.place.complete << "\n";
    }
  }
  return 0;
}

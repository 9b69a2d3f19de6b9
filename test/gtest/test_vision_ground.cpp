// The ground under the UAV from the depth camera (paper Sec. 5.2) and its use for the colour
// camera's plates while grasping: "The LiDAR height measurement was not used during the grasping
// or placing of a brick. Instead, we used a ground plane distance estimated from the RealSense".
// The UAV's altitude estimate (GPS frame: barometer + Garmin) drifts by centimetres; a plate seen
// from 0.5 m at the fish-eye's angle moves twice that far when its plane is taken from it.
#include <gtest/gtest.h>

#include "vision_test_util.h"
#include "wall_building/render/depth_camera.h"
#include "wall_building/render/fisheye_renderer.h"
#include "wall_building/vision/pipeline.h"

using namespace wall_building;
using namespace wall_building::render::test;
using wall_building::vision::test::depthK;
namespace rd = wall_building::render;
namespace vn = wall_building::vision;

namespace
{
/// A pose as the UAV's estimate gives it: `dz` [m] higher than the truth.
Eigen::Isometry3d raised(Eigen::Isometry3d T, double dz)
{
  T.translation().z() += dz;
  return T;
}

/// A RED brick under the body and two more bricks of the stack's row beside it.
rd::Scene stack()
{
  return rd::buildScene({ brick(rd::BodyType::BRICK_RED, { 0.0, 0.0, 0.1 }, 0.0),
                          brick(rd::BodyType::BRICK_RED, { 0.67, 0.0, 0.1 }, 0.0),
                          brick(rd::BodyType::BRICK_RED, { -0.67, 0.0, 0.1 }, 0.0) },
                        "", rd::SceneConfig());
}
}  // namespace

TEST(FineGround, TheGroundOfTheDepthImageInTheEstimatesFrame)
{
  rd::DepthCameraSim sim(d435(), rd::DepthNoiseParams(), 0.0, 3);  // with the D435's noise
  cv::Mat mm(480, 848, CV_16UC1);
  const rd::Scene s = stack();
  for (const double h : { 0.35, 0.5, 0.8 })
  {
    const Eigen::Isometry3d T = downCamera({ 0.15, 0.05, h }, 0.3);
    sim.render(s, T, mm);
    for (const double dz : { 0.0, 0.05, -0.05 })
    {
      // from a start one histogram bin off: the ground in the frame of the estimate, within 3 mm
      const double g = vn::fineGroundZ(mm, depthK(), raised(T, dz), dz + 0.01);
      EXPECT_NEAR(g, dz, 0.003) << "camera " << h << " m, estimate " << dz << " m high";
    }
    // from the brick tops (0.2 m up; nearer than the D435's 0.17 m minimum range from 0.35 m):
    // their mode, not the ground (the kernel is local)
    if (h > 0.4)
    {
      EXPECT_NEAR(vn::fineGroundZ(mm, depthK(), T, 0.2), 0.2, 0.01) << h;
    }
  }
  // Nothing to refine: NaN, never a made-up ground.
  const Eigen::Isometry3d T = downCamera({ 0.0, 0.0, 0.5 });
  EXPECT_TRUE(std::isnan(vn::fineGroundZ(cv::Mat::zeros(480, 848, CV_16UC1), depthK(), T, 0.0)));
  sim.render(s, T, mm);
  EXPECT_TRUE(std::isnan(vn::fineGroundZ(mm, depthK(), T, 1.0))) << "no pixel near the start";
  EXPECT_TRUE(std::isnan(vn::fineGroundZ(mm, depthK(), T, NAN)));
  EXPECT_TRUE(std::isnan(vn::fineGroundZ(mm(cv::Rect(0, 0, 424, 240)).clone(), depthK(), T, 0.0))) << "wrong size";
  cv::Mat f32;
  mm.convertTo(f32, CV_32FC1, 1e-3);
  EXPECT_NEAR(vn::fineGroundZ(f32, depthK(), T, 0.01), vn::fineGroundZ(mm, depthK(), T, 0.01), 1e-6) << "[m] = [mm]";
}

// Grasping with the altitude estimate 5 cm off: the tracked brick's position (and so the BRICK
// estimator's measurement) stays within 1 cm with the depth camera's ground, and is 2-10 cm off on
// the estimate's ground (the defect this fixes: session 7's carried bricks 3-7 cm off-centre).
TEST(FineGround, GraspedPlateOnTheDepthCamerasGround)
{
  const rd::OcamModel model(bluefox());
  rd::FisheyeParams fp;
  fp.noise_sigma = 2.0;
  rd::FisheyeRenderer fish(model, fp, 5);
  rd::DepthCameraSim depth(d435(), rd::DepthNoiseParams(), 0.0, 5);
  const rd::Scene s = stack();
  cv::Mat mm(480, 848, CV_16UC1), bgr(480, 752, CV_8UC3);
  for (const bool from_depth : { true, false })
    for (const double h : { 0.45, 0.6 })
    {
      vn::PipelineParams p;
      p.plate_ground_from_depth = from_depth;
      vn::Pipeline pipe(depthK(), model, p);
      vn::ModeRequest m;
      m.mode = vn::Mode::GRASP;
      m.colour = vn::TYPE_RED;
      pipe.setMode(m);
      // the fish-eye on the body's left (paper Sec. 2), the D435 under a front motor
      const Eigen::Isometry3d Tc = downCamera({ 0.0, 0.2, h }, 0.0), Td = downCamera({ 0.2, -0.15, h - 0.05 }, 0.0);
      double worst = 0, best = 1e9;
      for (int i = 0; i < 4; ++i)
      {
        const double t = 0.05 * i;
        depth.render(s, Td, mm);
        fish.render(s, Tc, bgr);
        pipe.processDepth(mm, raised(Td, 0.05), t);
        const vn::ColourResult r = pipe.processColour(bgr, raised(Tc, 0.05), t);
        ASSERT_GE(r.tracked, 0) << "camera " << h << " m";
        EXPECT_EQ(r.ground_from_depth, from_depth);
        const double e = r.bricks[size_t(r.tracked)].position.head<2>().norm();
        worst = std::max(worst, e);
        best = std::min(best, e);
      }
      if (from_depth)
        EXPECT_LT(worst, 0.01) << "camera " << h << " m";
      else
        EXPECT_GT(best, 0.02) << "camera " << h << " m: the estimate's ground should be off";
    }
}

// The depth ground is not used when it disagrees with ground_z beyond the tolerance (e.g. a UAV
// over a wide pile) or when the camera is high (the D435's noise grows with range squared).
TEST(FineGround, NotUsedWhenImplausibleOrHigh)
{
  const rd::OcamModel model(bluefox());
  rd::FisheyeRenderer fish(model, rd::FisheyeParams(), 5);
  rd::DepthCameraSim depth(d435(), rd::DepthNoiseParams(), 0.0, 5);
  const rd::Scene s = stack();
  cv::Mat mm(480, 848, CV_16UC1), bgr(480, 752, CV_8UC3);
  vn::ModeRequest m;
  m.mode = vn::Mode::GRASP;
  m.colour = vn::TYPE_RED;
  struct Case
  {
    double h, dz;
    bool used;
  };
  for (const Case c : { Case{ 0.6, 0.05, true }, Case{ 0.6, 0.2, false }, Case{ 2.0, 0.0, false } })
  {
    vn::Pipeline pipe(depthK(), model, vn::PipelineParams());
    pipe.setMode(m);
    const Eigen::Isometry3d Tc = downCamera({ 0.0, 0.2, c.h }, 0.0), Td = downCamera({ 0.2, -0.15, c.h }, 0.0);
    depth.render(s, Td, mm);
    fish.render(s, Tc, bgr);
    pipe.processDepth(mm, raised(Td, c.dz), 0.0);
    const vn::ColourResult r = pipe.processColour(bgr, raised(Tc, c.dz), 0.05);
    EXPECT_EQ(r.ground_from_depth, c.used) << "camera " << c.h << " m, estimate " << c.dz << " m high";
    EXPECT_DOUBLE_EQ(r.plate_ground_z, c.used ? r.plate_ground_z : 0.0);
    // a stale depth frame is not used either
    const vn::ColourResult late = pipe.processColour(bgr, raised(Tc, c.dz), 1.0);
    EXPECT_FALSE(late.ground_from_depth);
  }
}

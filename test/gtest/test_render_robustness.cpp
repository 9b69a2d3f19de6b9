// No crash and sane output with the camera inside a box, looking at the sky, under the ground;
// scene building: plates, what a UAV sees of itself, degenerate bodies.
#include <gtest/gtest.h>

#include "render_test_util.h"
#include "wall_building/render/depth_camera.h"
#include "wall_building/render/fisheye_renderer.h"

using namespace wall_building::render;
using namespace wall_building::render::test;

namespace
{
Scene arenaLike()
{
  std::vector<Body> b = { body(uint8_t(BodyType::UAV_WALL), "wall", Eigen::Vector3d(0, 0, 0.85), Eigen::Vector3d(4, 0.3, 1.7)),
                          brick(BodyType::BRICK_BLUE, Eigen::Vector3d(1, 1, 0.1)),
                          body(uint8_t(BodyType::TAKEOFF_AREA), "takeoff", Eigen::Vector3d(0, -5, 0.001),
                               Eigen::Vector3d(20, 5, 0.002)) };
  return buildScene(b, "", SceneConfig());
}
}  // namespace

TEST(Robustness, CameraInsideABox)
{
  const Scene s = arenaLike();
  DepthCameraSim depth(d435(), DepthNoiseParams(), 0.5, 1);
  FisheyeRenderer fish(OcamModel(bluefox()), FisheyeParams(), 1);
  cv::Mat mm(480, 848, CV_16UC1), bgr(480, 752, CV_8UC3);
  for (const Eigen::Vector3d& p : { Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(1.9, 0.14, 1.69), Eigen::Vector3d(1, 1, 0.05) })
  {
    depth.render(s, downCamera(p, 0.3), mm);
    fish.render(s, downCamera(p, 0.3), bgr);
    // Inside the wall block everything is the block's inside, closer than 1.7 m.
    double lo, hi;
    cv::minMaxLoc(depth.inverseDepth(), &lo, &hi);
    EXPECT_GT(lo, 1.0 / 2.0) << p.transpose();
    EXPECT_GT(cv::countNonZero(bgr.reshape(1)), 0);
  }
}

TEST(Robustness, PointingAtTheSkyAndUnderTheGround)
{
  const Scene s = arenaLike();
  DepthNoiseParams np;
  DepthCameraSim depth(d435(), np, 0.5, 1);
  FisheyeParams fp;
  fp.noise_sigma = 0;
  FisheyeRenderer fish(OcamModel(bluefox()), fp, 1);
  cv::Mat mm(480, 848, CV_16UC1), bgr(480, 752, CV_8UC3);
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();  // optical z = world +z
  up.translation() = Eigen::Vector3d(10, 10, 3);
  depth.render(s, up, mm);
  EXPECT_EQ(cv::countNonZero(mm), 0);
  fish.render(s, up, bgr);
  const cv::Vec3b centre = bgr.at<cv::Vec3b>(230, 364);
  EXPECT_EQ(centre, cv::Vec3b(150, 160, 170));  // the sky colour
  Eigen::Isometry3d below = downCamera(Eigen::Vector3d(5, 5, -1));
  depth.render(s, below, mm);
  fish.render(s, below, bgr);
  EXPECT_EQ(cv::countNonZero(mm), 0);
  // Degenerate poses: at the ground, huge coordinates.
  depth.render(s, downCamera(Eigen::Vector3d(0, -5, 0.0)), mm);
  fish.render(s, downCamera(Eigen::Vector3d(0, -5, 0.0)), bgr);
  depth.render(s, downCamera(Eigen::Vector3d(1e7, -1e7, 2.0)), mm);
  fish.render(s, downCamera(Eigen::Vector3d(1e7, -1e7, 2.0)), bgr);
  const Eigen::Isometry3d nan = downCamera(Eigen::Vector3d(NAN, 0, 2.0));
  depth.render(s, nan, mm);
  fish.render(s, nan, bgr);
  EXPECT_EQ(cv::countNonZero(mm), 0);
  EXPECT_EQ(cv::countNonZero(bgr.reshape(1)), 0);
  // A body with a NaN pose is skipped, not drawn.
  std::vector<Body> b = { brick(BodyType::BRICK_RED, Eigen::Vector3d(NAN, 0, 0.1)) };
  const Scene bad = buildScene(b, "", SceneConfig());
  EXPECT_TRUE(bad.boxes.empty());
  depth.render(bad, downCamera(Eigen::Vector3d(0, 0, 2)), mm);
  fish.render(bad, downCamera(Eigen::Vector3d(0, 0, 2)), bgr);
}

TEST(SceneBuilder, PlatesSelfModelAndDegenerateBodies)
{
  SceneConfig cfg;
  cfg.feet = { { 0.25, 0.25, -0.42 }, { 0.25, -0.25, -0.42 }, { -0.25, 0.25, -0.42 }, { -0.25, -0.25, -0.42 } };
  cfg.leg_tops = { { 0.1, 0.1, -0.05 }, { 0.1, -0.1, -0.05 }, { -0.1, 0.1, -0.05 }, { -0.1, -0.1, -0.05 } };
  std::vector<Body> b = { brick(BodyType::BRICK_RED, { 0, 0, 0.1 }), brick(BodyType::BRICK_GREEN, { 1, 0, 0.1 }),
                          brick(BodyType::BRICK_BLUE, { 2, 0, 0.1 }), brick(BodyType::BRICK_ORANGE, { 3, 0, 0.1 }),
                          body(uint8_t(BodyType::UAV), "uav1", { 0, 0, 2 }, { 0.65, 0.65, 0.45 }),
                          body(uint8_t(BodyType::UAV), "uav2", { 5, 0, 2 }, { 0.65, 0.65, 0.45 }),
                          body(uint8_t(BodyType::BORDER), "net", { 0, 0, 10 }, { 40, 0.1, 20 }),
                          body(uint8_t(BodyType::UAV_WALL), "flat", { 0, 0, 1 }, { 1, 0, 1 }) };
  const Scene s = buildScene(b, "uav1", cfg);
  // 4 bricks + 1 + 1 + 1 + 3 plates; uav1: 4 legs + rod + magnet; uav2 also frame + 2 arms.
  EXPECT_EQ(s.boxes.size(), 4u + 6u + 6u + 9u);
  EXPECT_NEAR(s.boxes[1].centre.z(), 0.203, 1e-9);  // red plate on top
  EXPECT_NEAR(s.boxes[1].half.x(), 0.10, 1e-9);
  EXPECT_NEAR(s.boxes[9].centre.x(), 3.805, 1e-9);  // third orange plate
  // uav1's left-front leg ends at its foot.
  const Box& leg = s.boxes[10];
  EXPECT_TRUE(insideBox(leg, Eigen::Vector3d(0.25, 0.25, 2 - 0.42), 1e-6));
  EXPECT_TRUE(insideBox(leg, Eigen::Vector3d(0.1, 0.1, 2 - 0.05), 1e-6));
  EXPECT_FALSE(insideBox(leg, Eigen::Vector3d(0, 0, 2), 0.0));
  // No box of uav1 contains its cameras' positions.
  for (size_t i = 10; i < 16; ++i)
    EXPECT_FALSE(insideBox(s.boxes[i], Eigen::Vector3d(0.05, 0.17, 2 - 0.10))) << i;
}

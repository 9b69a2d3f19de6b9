// Pinhole depth renderer: exact depth over flat ground, agreement with a brute-force ray caster,
// occlusion (a brick in a channel hides the floor), near-plane clipping close above a brick.
#include <gtest/gtest.h>

#include <random>

#include "render_test_util.h"
#include "wall_building/render/depth_camera.h"

using namespace wall_building::render;
using namespace wall_building::render::test;

namespace
{
DepthNoiseParams ideal()
{
  DepthNoiseParams p;
  p.noise = false;
  p.left_band = false;
  p.occlusion_shadows = false;
  return p;
}

/// Fraction of pixels where the renderer and the ray caster differ by more than `tol` [m].
double mismatch(const cv::Mat& a, const cv::Mat& b, double tol)
{
  int bad = 0;
  for (int v = 0; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u)
      bad += std::abs(a.at<float>(v, u) - b.at<float>(v, u)) > tol;
  return double(bad) / (a.rows * a.cols);
}
}  // namespace

TEST(DepthRenderer, CentreOverFlatGroundIsTheTrueDistance)
{
  DepthCameraSim cam(d435(), ideal(), 1.0, 1);
  cv::Mat mm(480, 848, CV_16UC1);
  for (double h : { 0.5, 1.0, 2.0, 4.5, 9.0 })
    for (double tilt_deg : { 0.0, 10.0, 25.0 })
    {
      Eigen::Isometry3d T = downCamera(Eigen::Vector3d(3, -2, h), 0.7);
      T.linear() = T.linear() * Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
      cam.render(Scene(), T, mm);
      const double truth = h / std::cos(tilt_deg * M_PI / 180);  // along the optical axis
      EXPECT_NEAR(mm.at<uint16_t>(240, 424) * 1e-3, truth, 1e-3) << "h " << h << " tilt " << tilt_deg;
    }
}

TEST(DepthRenderer, MatchesRayCasterOnRandomScenes)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  const PinholeIntrinsics k = d435();
  PinholeDepthRenderer r(k);
  for (int trial = 0; trial < 6; ++trial)
  {
    std::vector<Body> bodies;
    for (int i = 0; i < 25; ++i)
    {
      Body b = body(uint8_t(BodyType::UAV_WALL), "b", Eigen::Vector3d(3 * U(rng), 3 * U(rng), 0.3 + 0.3 * U(rng)),
                    Eigen::Vector3d(0.2 + 0.9 * std::abs(U(rng)), 0.2 + 0.5 * std::abs(U(rng)), 0.1 + 0.6 * std::abs(U(rng))));
      b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI * U(rng), Eigen::Vector3d(U(rng), U(rng), 1).normalized()));
      bodies.push_back(b);
    }
    const Scene s = buildScene(bodies, "", SceneConfig());
    Eigen::Isometry3d T = downCamera(Eigen::Vector3d(U(rng), U(rng), 2.5 + U(rng)), M_PI * U(rng));
    T.linear() = T.linear() * Eigen::AngleAxisd(0.4 * U(rng), Eigen::Vector3d::UnitX()).toRotationMatrix();
    cv::Mat inv;
    r.render(s, T, inv);
    const cv::Mat ref = raycastDepth(s, k, T);
    // Only pixels on silhouette edges may differ (a pixel centre within float rounding of an edge).
    EXPECT_LT(mismatch(toDepth(inv), ref, 1e-3), 2e-3) << "trial " << trial;
  }
}

TEST(DepthRenderer, BrickInChannelHidesTheFloor)
{
  // A 1.7 m wall block with its channel floor on top; a red brick resting on the floor.
  std::vector<Body> bodies = { body(uint8_t(BodyType::UAV_WALL), "wall", Eigen::Vector3d(0, 0, 0.85),
                                    Eigen::Vector3d(4.0, 0.3, 1.7)),
                               brick(BodyType::BRICK_RED, Eigen::Vector3d(0.5, 0, 1.8)) };
  const Scene s = buildScene(bodies, "", SceneConfig());
  const PinholeIntrinsics k = d435();
  PinholeDepthRenderer r(k);
  const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(0.5, 0, 3.5));
  cv::Mat inv;
  r.render(s, T, inv);
  const cv::Mat z = toDepth(inv);
  EXPECT_NEAR(z.at<float>(240, 424), 3.5 - 1.906, 1e-4);  // the plate on the brick
  // Pixel over the brick but off the plate (brick top at 1.9 m): 0.13 m along x from its centre.
  const int u_brick = static_cast<int>(std::lround(424 + 424 * 0.13 / (3.5 - 1.9)));
  EXPECT_NEAR(z.at<float>(240, u_brick), 3.5 - 1.9, 1e-4);
  // Beside the brick the channel floor (1.7 m); beyond the block the ground.
  const int u_floor = static_cast<int>(std::lround(424 + 424 * 0.4 / 1.8));
  EXPECT_NEAR(z.at<float>(240, u_floor), 3.5 - 1.7, 1e-4);
  EXPECT_NEAR(z.at<float>(20, 424), 3.5, 1e-4);
  EXPECT_LT(mismatch(z, raycastDepth(s, k, T), 1e-3), 2e-3);
}

TEST(DepthRenderer, ClipsCorrectlyCloseAboveABrick)
{
  // Gripper-first descent: the camera 0.2 m above a blue brick's plate, tilted like the mount.
  std::vector<Body> bodies = { brick(BodyType::BRICK_BLUE, Eigen::Vector3d(0, 0, 0.1), 0.3),
                               brick(BodyType::BRICK_ORANGE, Eigen::Vector3d(0.2, 0.35, 0.1), 0.1) };
  const Scene s = buildScene(bodies, "", SceneConfig());
  const PinholeIntrinsics k = d435();
  PinholeDepthRenderer r(k);
  for (double tilt : { 0.0, 0.17, 0.6 })
  {
    Eigen::Isometry3d T = downCamera(Eigen::Vector3d(0.05, 0.02, 0.206 + 0.2));
    T.linear() = T.linear() * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
    cv::Mat inv;
    r.render(s, T, inv);
    const cv::Mat z = toDepth(inv);
    if (tilt < 0.2)  // the centre ray still hits the plate
    {
      EXPECT_NEAR(z.at<float>(240, 424), 0.2 / std::cos(tilt), 1e-3) << "tilt " << tilt;
    }
    EXPECT_LT(mismatch(z, raycastDepth(s, k, T), 1e-3), 2e-3) << "tilt " << tilt;
  }
  // Faces crossing the near plane: the camera 3 cm beside a wall face, looking along it.
  std::vector<Body> wall = { body(uint8_t(BodyType::UAV_WALL), "w", Eigen::Vector3d(0, 0.18, 0.85),
                                  Eigen::Vector3d(4, 0.3, 1.7)) };
  const Scene sw = buildScene(wall, "", SceneConfig());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // looking along world +x, image right = -y
  T.linear() = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  T.translation() = Eigen::Vector3d(-1.0, 0.0, 1.0);
  cv::Mat inv;
  r.render(sw, T, inv);
  EXPECT_LT(mismatch(toDepth(inv), raycastDepth(sw, k, T), 1e-3), 2e-3);
}

TEST(DepthRenderer, SkippedBoxesAreNotDrawn)
{
  std::vector<Body> bodies = { body(uint8_t(BodyType::UAV_WALL_WING), "wing", Eigen::Vector3d(0, 0, 1.0),
                                    Eigen::Vector3d(2, 2, 0.01)) };
  const Scene s = buildScene(bodies, "", SceneConfig());
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_EQ(s.boxes[0].material, Material::TRANSPARENT);
  DepthCameraSim never(d435(), ideal(), 0.0, 1), always(d435(), ideal(), 1.0, 1);
  cv::Mat mm(480, 848, CV_16UC1);
  const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(0, 0, 3));
  never.render(s, T, mm);
  EXPECT_EQ(mm.at<uint16_t>(240, 424), 3000);
  always.render(s, T, mm);
  EXPECT_EQ(mm.at<uint16_t>(240, 424), 1995);
}

// Detectors on images rendered by the camera simulation (wall_building_render) with ground truth:
// plates and brick types from the fish-eye at 2.0 and 0.8 m, a wall block from depth, the place
// spot at the left end of an empty channel.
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
/// A down camera with image x = world x rotated by yaw.
Eigen::Isometry3d cam(const Eigen::Vector3d& p, double yaw)
{
  return downCamera(p, yaw);
}
}  // namespace

TEST(RenderedPlates, BrickPositionTypeAndHeading)
{
  const rd::OcamModel model(bluefox());
  rd::FisheyeParams fp;
  fp.noise_sigma = 2.0;
  rd::FisheyeRenderer r(model, fp, 7);
  vn::PlateDetector det(model, vn::PlateParams());
  cv::Mat img(480, 752, CV_8UC3);
  struct Case
  {
    rd::BodyType type;
    uint8_t want;
    Eigen::Vector3d pos;
    double yaw, height;
  };
  const Case cases[] = { { rd::BodyType::BRICK_RED, vn::TYPE_RED, { 0.1, 0.2, 0.1 }, 0.3, 2.0 },
                         { rd::BodyType::BRICK_GREEN, vn::TYPE_GREEN, { -0.2, 0.1, 0.1 }, 1.2, 2.0 },
                         { rd::BodyType::BRICK_BLUE, vn::TYPE_BLUE, { 0.1, -0.1, 0.1 }, -0.4, 0.8 },
                         { rd::BodyType::BRICK_RED, vn::TYPE_RED, { 0.05, 0.15, 0.1 }, 2.0, 0.8 },
                         { rd::BodyType::BRICK_ORANGE, vn::TYPE_ORANGE, { 0.3, 0.0, 0.1 }, 0.1, 2.5 } };
  for (const Case& c : cases)
  {
    const rd::Scene s = rd::buildScene({ brick(c.type, c.pos, c.yaw) }, "", rd::SceneConfig());
    const Eigen::Isometry3d T = cam(Eigen::Vector3d(0, 0, c.height), 0.2);
    r.render(s, T, img);
    std::vector<vn::Detection> out;
    det.detect(img, T, 0.0, vn::TYPE_UNKNOWN, out);
    ASSERT_EQ(out.size(), 1u) << "type " << int(c.want) << " at " << c.height << " m";
    EXPECT_EQ(out[0].type, c.want);
    EXPECT_LT((out[0].position.head<2>() - c.pos.head<2>()).norm(), 0.03);
    EXPECT_LT(vn::halfAngleDiff(out[0].heading, c.yaw), 0.05) << "type " << int(c.want) << " at " << c.height << " m";
    // Grasping one colour: the others are not reported.
    out.clear();
    det.detect(img, T, 0.0, c.want == vn::TYPE_RED ? vn::TYPE_GREEN : vn::TYPE_RED, out);
    EXPECT_TRUE(out.empty());
  }
}

TEST(RenderedDepth, WallBlockAndPlaceSpot)
{
  rd::DepthNoiseParams np;
  np.noise = false;
  rd::DepthCameraSim sim(d435(), np, 0.0, 1);
  vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
  const double yaw = 0.4;
  const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));
  const rd::Body wall = body(uint8_t(rd::BodyType::UAV_WALL), "wall", { 0.0, 0.0, 0.85 }, { 4.0, 0.3, 1.7 }, yaw);
  const rd::Scene s = rd::buildScene({ wall }, "", rd::SceneConfig());
  cv::Mat mm(480, 848, CV_16UC1);
  vn::ModeRequest m;
  m.mode = vn::Mode::SCAN;
  pipe.setMode(m);
  const Eigen::Isometry3d T = cam(Eigen::Vector3d(0.1, -0.1, 4.5), yaw);
  sim.render(s, T, mm);
  const vn::DepthResult r = pipe.processDepth(mm, T, 0.0);
  ASSERT_TRUE(r.ground);
  EXPECT_NEAR(r.ground_estimate.ground_z, 0.0, 0.05);
  ASSERT_GE(r.walls.size(), 1u);
  EXPECT_LT(r.walls[0].position.head<2>().norm(), 0.3);
  EXPECT_LT(vn::halfAngleDiff(r.walls[0].heading, yaw), 0.05);
  EXPECT_NEAR(r.walls[0].position.z(), 1.7, 0.1);
  // Placing a RED brick: the left end (world -dir, image left) in view 1.3 m above the wall.
  m.mode = vn::Mode::PLACE;
  m.layer = 1;
  m.carried = vn::TYPE_RED;
  pipe.setMode(m);
  const Eigen::Vector2d above = -1.2 * dir;
  const Eigen::Isometry3d P = cam(Eigen::Vector3d(above.x(), above.y(), 3.0), yaw);
  sim.render(s, P, mm);
  vn::DepthResult pr;
  for (int i = 0; i < 6; ++i)  // the mask is built over the first frames
    pr = pipe.processDepth(mm, P, 0.1 * i);
  ASSERT_TRUE(pr.place.wall);
  EXPECT_TRUE(pr.place.left_end_visible);
  ASSERT_TRUE(pr.place.spot);
  const Eigen::Vector2d gt = -2.0 * dir + (0.05 + 0.15) * dir;
  EXPECT_LT(std::abs(dir.dot(pr.place.position.head<2>() - gt)), 0.05);
}

// A RED brick on top of a three-brick pillar (UGV stack, 0.6 m), seen from the 4.5 m scanning
// altitude 2.5 m to its side: Alg. 2's 0.2 m plane alone would put it ~0.25 m off; the side
// face's colour puts it on layer 3.
TEST(RenderedPlates, PlateOnAPillarAtItsLayer)
{
  const rd::OcamModel model(bluefox());
  rd::FisheyeRenderer r(model, rd::FisheyeParams(), 3);
  vn::PlateDetector det(model, vn::PlateParams());
  cv::Mat img(480, 752, CV_8UC3);
  std::vector<rd::Body> pillar;
  for (int k = 0; k < 3; ++k)
    pillar.push_back(brick(rd::BodyType::BRICK_RED, { 0.0, 0.0, 0.1 + 0.2 * k }, 0.0));
  const rd::Scene s = rd::buildScene(pillar, "", rd::SceneConfig());
  const Eigen::Isometry3d T = cam(Eigen::Vector3d(0.2, -2.5, 4.5), 0.0);
  r.render(s, T, img);
  std::vector<vn::Detection> out;
  det.detect(img, T, 0.0, vn::TYPE_UNKNOWN, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].type, vn::TYPE_RED);
  EXPECT_NEAR(out[0].position.z(), 0.5, 1e-9);
  EXPECT_LT(out[0].position.head<2>().norm(), 0.1);
  // Without the layer test the plate lands beside the pillar.
  vn::PlateParams flat;
  flat.height.enabled = false;
  vn::PlateDetector det_flat(model, flat);
  out.clear();
  det_flat.detect(img, T, 0.0, vn::TYPE_UNKNOWN, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_GT(out[0].position.head<2>().norm(), 0.2);
}

// Two ORANGE bricks end to end (0.2 m apart, as in the UAV stack's row) seen obliquely: the side
// face of one hides the gap, so only the plate layout (0.805 m) tells the six plates apart.
TEST(RenderedPlates, OrangeBricksFromTheirPlateLayout)
{
  const rd::OcamModel model(bluefox());
  rd::FisheyeRenderer r(model, rd::FisheyeParams(), 5);
  vn::PlateDetector det(model, vn::PlateParams());
  cv::Mat img(480, 752, CV_8UC3);
  const rd::Scene s = rd::buildScene({ brick(rd::BodyType::BRICK_ORANGE, { 0.0, 0.0, 0.1 }, 0.0),
                                       brick(rd::BodyType::BRICK_ORANGE, { 2.0, 0.0, 0.1 }, 0.0) },
                                     "", rd::SceneConfig());
  const Eigen::Isometry3d T = cam(Eigen::Vector3d(-2.0, 0.5, 4.5), 0.3);
  r.render(s, T, img);
  std::vector<vn::Detection> out;
  det.detect(img, T, 0.0, vn::TYPE_ORANGE, out);
  ASSERT_EQ(out.size(), 2u);
  for (const vn::Detection& d : out)
  {
    const double gx = d.position.x() > 1.0 ? 2.0 : 0.0;
    EXPECT_LT((d.position.head<2>() - Eigen::Vector2d(gx, 0.0)).norm(), 0.05);
    EXPECT_LT(vn::halfAngleDiff(d.heading, 0.0), 0.05);
  }
}

// A wall block under the paper's 0.6 m RMS depth noise at 4.5 m (Sec. 5.2, seeded): found whole,
// centre within 0.3 m, heading within 0.05 rad.
TEST(RenderedDepth, WallUnderScanningNoise)
{
  rd::DepthNoiseParams np;  // defaults: the paper's outdoor error
  rd::DepthCameraSim sim(d435(), np, 0.5, 11);
  vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
  vn::ModeRequest m;
  m.mode = vn::Mode::SCAN;
  pipe.setMode(m);
  const double yaw = -0.6;
  const rd::Body wall = body(uint8_t(rd::BodyType::UAV_WALL), "wall", { 1.0, 2.0, 0.85 }, { 4.0, 0.3, 1.7 }, yaw);
  const rd::Scene s = rd::buildScene({ wall }, "", rd::SceneConfig());
  cv::Mat mm(480, 848, CV_16UC1);
  int found = 0;
  for (int i = 0; i < 10; ++i)
  {
    const Eigen::Isometry3d T = cam(Eigen::Vector3d(1.0 + 0.05 * i, 2.1, 4.5), yaw);
    sim.render(s, T, mm);
    const vn::DepthResult r = pipe.processDepth(mm, T, 0.1 * i);
    for (const vn::Detection& d : r.walls)
      if ((d.position.head<2>() - Eigen::Vector2d(1.0, 2.0)).norm() < 0.3 && vn::halfAngleDiff(d.heading, yaw) < 0.05)
      {
        ++found;
        break;
      }
  }
  EXPECT_GE(found, 9);
}

// An ORANGE brick with a BLUE brick end to end beyond it (0.22 m gap, as in the UGV stack): the
// BLUE brick's middle plate lies 0.805 m beyond the ORANGE end plate, where a partner plate would
// be; it is typed BLUE, so the end plate is not taken for a middle one (no second ORANGE brick).
TEST(RenderedPlates, OrangePartnerPlateNotAnotherBricks)
{
  const rd::OcamModel model(bluefox());
  rd::FisheyeRenderer r(model, rd::FisheyeParams(), 9);
  vn::PlateDetector det(model, vn::PlateParams());
  cv::Mat img(480, 752, CV_8UC3);
  const rd::Scene s = rd::buildScene({ brick(rd::BodyType::BRICK_ORANGE, { 0.0, 0.0, 0.1 }, 0.0),
                                       brick(rd::BodyType::BRICK_BLUE, { 1.72, 0.0, 0.1 }, 0.0) },
                                     "", rd::SceneConfig());
  for (const Eigen::Vector3d& c : { Eigen::Vector3d(0.8, -1.0, 4.5), Eigen::Vector3d(0.5, 1.5, 4.5) })
  {
    const Eigen::Isometry3d T = cam(c, 0.1);
    r.render(s, T, img);
    std::vector<vn::Detection> out;
    det.detect(img, T, 0.0, vn::TYPE_UNKNOWN, out);
    int orange = 0;
    for (const vn::Detection& d : out)
      if (d.type == vn::TYPE_ORANGE)
      {
        ++orange;
        EXPECT_LT(d.position.head<2>().norm(), 0.1) << "camera " << c.transpose();
      }
    EXPECT_EQ(orange, 1) << "camera " << c.transpose();
  }
}

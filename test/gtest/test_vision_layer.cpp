// The layer of a plate from its stack's silhouette (src/vision/plate_layer.cpp) on fish-eye images
// rendered from the 4.5 m scanning altitude: UGV pillar tops are put on their layer or not
// reported, never on the 0.2 m plane beside their pillar; bricks on the ground stay found.
#include <gtest/gtest.h>

#include "vision_test_util.h"
#include "wall_building/render/fisheye_renderer.h"
#include "wall_building/vision/plate_detector.h"

using namespace wall_building;
using namespace wall_building::render::test;
namespace rd = wall_building::render;
namespace vn = wall_building::vision;

namespace
{
constexpr double PI_2 = 1.5707963267948966;

/// A pillar of n bricks of type t standing at (x, y) with heading yaw.
void pillar(std::vector<rd::Body>& out, rd::BodyType t, double x, double y, int n, double yaw)
{
  for (int k = 0; k < n; ++k)
    out.push_back(brick(t, { x, y, 0.1 + 0.2 * k }, yaw));
}

/// Scanning detections (all types) in the image of `bodies` seen straight down from `cam`.
std::vector<vn::Detection> scan(const std::vector<rd::Body>& bodies, const Eigen::Vector3d& cam, double yaw, int seed)
{
  const rd::OcamModel model(bluefox());
  rd::FisheyeRenderer r(model, rd::FisheyeParams(), seed);
  vn::PlateDetector det(model, vn::PlateParams());
  cv::Mat img(480, 752, CV_8UC3);
  const Eigen::Isometry3d T = downCamera(cam, yaw);
  r.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, img);
  std::vector<vn::Detection> out;
  det.detect(img, T, 0.0, vn::TYPE_UNKNOWN, out);
  return out;
}

/// Distance [m] from a detection to the nearest brick of its type (3-D, centres).
double nearestOfType(const vn::Detection& d, const std::vector<rd::Body>& bodies)
{
  double best = INFINITY;
  for (const rd::Body& b : bodies)
    if (b.type == d.type)
      best = std::min(best, (b.position - d.position).norm());
  return best;
}

/// True when a detection of `type` lies within tol [m] (3-D) of p.
bool found(const std::vector<vn::Detection>& ds, uint8_t type, const Eigen::Vector3d& p, double tol)
{
  for (const vn::Detection& d : ds)
    if (d.type == type && (d.position - p).norm() < tol)
      return true;
  return false;
}
}  // namespace

// The bench's scan12 view of the UGV stack: a RED pillar top (3 bricks, 0.6 m) seen 4.3 m away
// almost along its axis, its end face hidden by the GREEN pillar of its lane (0.22 m gap, same
// height).  Its height cannot be seen: Alg. 2's 0.2 m plane put it 0.4 m beyond the pillar (the
// old across-only test kept layer 1, the offset across being 1.1 m).  Not reported; a RED brick
// on the ground beside the stack is still found.
TEST(PlateLayer, PillarTopWithItsSideHiddenIsNotReportedBesideIt)
{
  std::vector<rd::Body> bodies;
  pillar(bodies, rd::BodyType::BRICK_RED, 0.0, 0.0, 3, PI_2);
  pillar(bodies, rd::BodyType::BRICK_GREEN, 0.0, -0.67, 3, PI_2);
  const Eigen::Vector3d ground_red(-0.9, -2.2, 0.1);
  bodies.push_back(brick(rd::BodyType::BRICK_RED, ground_red, 0.3));
  for (int seed = 1; seed <= 3; ++seed)
  {
    const std::vector<vn::Detection> ds = scan(bodies, Eigen::Vector3d(-1.12, -4.13, 4.5), 0.0, seed);
    for (const vn::Detection& d : ds)
      EXPECT_LT(nearestOfType(d, bodies), 0.15) << "type " << int(d.type) << " at " << d.position.transpose();
    EXPECT_TRUE(found(ds, vn::TYPE_RED, ground_red, 0.05)) << "seed " << seed;
  }
}

// A 4-brick RED pillar alone, seen 3.5 m away along its axis (0.3 m across: the old test needed
// 1 m across): its end face's silhouette reaches the ground beyond the 4-brick band, so the top
// is on layer 4 (z 0.7) at its place.
TEST(PlateLayer, PillarTopSeenAlongItsAxisAtItsLayer)
{
  std::vector<rd::Body> bodies;
  pillar(bodies, rd::BodyType::BRICK_RED, 0.0, 0.0, 4, PI_2);
  const std::vector<vn::Detection> ds = scan(bodies, Eigen::Vector3d(0.3, -3.5, 4.5), 0.4, 4);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].type, vn::TYPE_RED);
  EXPECT_NEAR(ds[0].position.z(), 0.7, 1e-9);
  EXPECT_LT(ds[0].position.head<2>().norm(), 0.1);
  EXPECT_LT(vn::halfAngleDiff(ds[0].heading, PI_2), 0.1);
}

// BLUE bricks on the ground end to end, 0.133 m apart (the UAV stack's BLUE row), seen along the
// row: beyond ~2.8 m from the nadir the next brick's top bridges the gap in the image and looks
// like a side face.  Every detection is on layer 1 at its brick; the bricks near the nadir, where
// the gap shows the ground, are found.
TEST(PlateLayer, GroundBricksInARowStayOnTheGround)
{
  std::vector<rd::Body> bodies;
  for (int i = 0; i < 5; ++i)
    bodies.push_back(brick(rd::BodyType::BRICK_BLUE, { 1.333 * i, 0.0, 0.1 }, 0.0));
  for (int seed = 1; seed <= 3; ++seed)
  {
    const std::vector<vn::Detection> ds = scan(bodies, Eigen::Vector3d(-1.5, 0.6, 4.5), 0.2 * seed, seed);
    for (const vn::Detection& d : ds)
    {
      EXPECT_LT(nearestOfType(d, bodies), 0.05) << "at " << d.position.transpose();
      EXPECT_NEAR(d.position.z(), 0.1, 1e-9);
    }
    EXPECT_TRUE(found(ds, vn::TYPE_BLUE, bodies[0].position, 0.05)) << "seed " << seed;
    EXPECT_TRUE(found(ds, vn::TYPE_BLUE, bodies[1].position, 0.05)) << "seed " << seed;
  }
}

// The UGV stack (arena constants: two lanes 0.75 m apart, pillars ORANGE, BLUE, GREEN, RED of 4 and
// 3 bricks, 0.22 m gaps) from eight scanning positions at 4.5 m around it: no detection off a
// brick (the old detector reported pillar tops on the 0.2 m plane, 0.3-0.8 m beside their pillars,
// and ORANGE bricks one plate spacing off); tops seen with the ground beyond their side are found.
namespace
{
/// The UGV stack at the origin, heading along y.
std::vector<rd::Body> ugvStack()
{
  std::vector<rd::Body> bodies;
  const rd::BodyType order[4] = { rd::BodyType::BRICK_ORANGE, rd::BodyType::BRICK_BLUE, rd::BodyType::BRICK_GREEN,
                                  rd::BodyType::BRICK_RED };
  const double len[4] = { 1.8, 1.2, 0.6, 0.3 };
  const double gap = (5.0 - 3.9) / 5.0;  // equal gaps between the pillars and at both ends
  for (int lane = 0; lane < 2; ++lane)
  {
    double y = -2.5;
    for (int i = 0; i < 4; ++i)
    {
      y += gap + 0.5 * len[i];
      pillar(bodies, order[i], lane == 0 ? 0.375 : -0.375, y, lane == 0 ? 4 : 3, PI_2);
      y += 0.5 * len[i];
    }
  }
  return bodies;
}
}  // namespace

TEST(PlateLayer, UgvStackWithoutFalsePositives)
{
  const std::vector<rd::Body> bodies = ugvStack();
  int tops = 0;
  for (int v = 0; v < 8; ++v)
  {
    const double x = v % 2 ? 1.5 : -1.5, y = -3.0 + 2.0 * (v / 2);
    const std::vector<vn::Detection> ds = scan(bodies, Eigen::Vector3d(x, y, 4.5), 0.3 * v, 10 + v);
    for (const vn::Detection& d : ds)
    {
      EXPECT_LT(nearestOfType(d, bodies), 0.3) << "view " << v << " type " << int(d.type) << " at " << d.position.transpose();
      tops += nearestOfType(d, bodies) < 0.1 && d.position.z() > 0.4;
    }
  }
  EXPECT_GE(tops, 8);  // pillar tops at their layer
}

// The UGV stack seen from 5.5-7 m away (outside the 4.5 m swath, still in the fish-eye): the two
// ORANGE pillars stand 0.75 m apart across, about the 0.805 m plate spacing, and seen obliquely
// their plates looked like partner plates across the brick (an ORANGE brick reported 1.1 m off,
// generated arena 2).  No detection off a brick.
TEST(PlateLayer, UgvStackFromAfarWithoutFalsePositives)
{
  const std::vector<rd::Body> bodies = ugvStack();
  // Eight directions, and the view of generated arena 2's scan23 in the stack's frame.
  std::vector<Eigen::Vector3d> views;
  for (int v = 0; v < 8; ++v)
  {
    const double a = 0.25 + v * M_PI / 4, r = 5.5 + 0.2 * v;
    views.emplace_back(r * std::cos(a), r * std::sin(a), 4.4);
  }
  views.emplace_back(6.02, 2.73, 4.4);
  for (size_t v = 0; v < views.size(); ++v)
  {
    const std::vector<vn::Detection> ds = scan(bodies, views[v], 0.3 * v, 20 + int(v));
    for (const vn::Detection& d : ds)
      EXPECT_LT(nearestOfType(d, bodies), 0.3) << "view " << v << " type " << int(d.type) << " at " << d.position.transpose();
  }
}

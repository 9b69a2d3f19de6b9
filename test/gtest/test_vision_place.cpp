// Place detection (paper Sec. 7.1) on depth images rendered by the camera simulation: the channel
// kept apart from its neighbour at the W joint, the start end where the channel begins, the heading
// along the mapped direction and never flipping between frames, no spot in a stretch not seen,
// the spot under the stereo noise.  Scenes built here (docs/detectors.md "Place detection").
#include <gtest/gtest.h>

#include "place_test_util.h"

using namespace wall_building;
using namespace wall_building::render::test;
using wall_building::vision::test::depthK;
namespace rd = wall_building::render;
namespace vn = wall_building::vision;

using namespace wall_building::vision::test::place_util;

// Channel i starts where channel i-1 ends, at 90 deg (the W joint).  The neighbour's block covers
// half of the channel's width before its start: the old detector took the merged region's
// leftmost point and a tilted axis.  The spot must be 0.05 m after the start (slot layout).
TEST(PlacePipeline, ChannelKeptApartFromItsNeighbourAtTheWJoint)
{
  const double h = M_PI / 4, h_prev = -M_PI / 4;
  const Eigen::Vector2d joint(0.0, 0.0), d = dirOf(h);
  const rd::Scene s = rd::buildScene({ block("prev", joint - 4.0 * dirOf(h_prev), h_prev), block("this", joint, h) }, "",
                                     rd::SceneConfig());
  for (bool hint : { true, false })
  {
    const PlaceRun r = place(s, joint + 1.0 * d, std::vector<double>(3, h), hint, h);
    for (const vn::PlaceResult& p : r.results)
    {
      ASSERT_TRUE(p.wall);
      EXPECT_TRUE(p.left_end_visible);
      ASSERT_TRUE(p.spot) << "hint " << hint;
      EXPECT_LT(std::abs(wrap(p.heading - h)), 0.03) << "hint " << hint;
      EXPECT_NEAR(d.dot(p.left_end.head<2>() - joint), 0.0, 0.05) << "hint " << hint;
      const Eigen::Vector2d gt = joint + (0.05 + 0.15) * d;
      EXPECT_LT(std::abs(d.dot(p.position.head<2>() - gt)), 0.05) << "hint " << hint;
      EXPECT_LT(std::abs(Eigen::Vector2d(-d.y(), d.x()).dot(p.position.head<2>() - gt)), 0.05) << "hint " << hint;
    }
  }
}

// Over the neighbour alone, 0.5-2 m before the channel's start at the W joint (full ROS trial seed
// 32, session 9: uav3, 1.9 m across its channel through GPS drift, hovered over the neighbour): the
// request's channel direction crosses the neighbour at 90 deg.  A strip of that direction laid
// across the neighbour holds its cross-section (the wall beside the strip all along it, in every
// bin) and is no channel: no wall is reported.  The old detector reported one there, and the
// mission's axis estimate (AxisWatch) followed it farther onto the neighbour.
TEST(PlacePipeline, NoChannelAcrossTheNeighbour)
{
  const double h = M_PI / 4, h_prev = -M_PI / 4;
  const Eigen::Vector2d joint(0.0, 0.0), d = dirOf(h);
  const rd::Scene s = rd::buildScene({ block("prev", joint - 4.0 * dirOf(h_prev), h_prev), block("this", joint, h) }, "",
                                     rd::SceneConfig());
  for (double back : { 0.5, 1.0, 1.5, 2.0 })
  {
    const PlaceRun r = place(s, joint - back * dirOf(h_prev), std::vector<double>(3, h), true, h);
    for (const vn::PlaceResult& p : r.results)
    {
      if (!p.wall)
        continue;
      // only the channel itself (from 1 m at the image's edge, its cross-section cut by the
      // border: the strip slides toward the image's middle, by 0.24 m at 1 m, still on its way)
      EXPECT_LT(std::abs(Eigen::Vector2d(-d.y(), d.x()).dot(p.left_end.head<2>() - joint)), 0.3)
          << back << " m before the joint: a strip across the neighbour, heading " << p.heading << " left end " << p.left_end.transpose() << " visible " << p.left_end_visible;
    }
  }
}

// The mission flies along the channel, so the depth camera's x axis lies across it: the old rule
// (axis toward the image's right) flipped with every small yaw change.  With the mapped direction
// the heading runs along it; without, it keeps the first frame's orientation.
TEST(PlacePipeline, HeadingAlongTheMappedDirectionAndNeverFlipping)
{
  const double h = 0.3;
  const Eigen::Vector2d start(0.0, 0.0), d = dirOf(h);
  const rd::Scene s = rd::buildScene({ block("this", start, h) }, "", rd::SceneConfig());
  std::vector<double> yaws;
  for (int i = 0; i < 8; ++i)
    yaws.push_back(h + M_PI / 2 + (i % 2 ? 0.04 : -0.04));  // image x across the channel, jittering
  const PlaceRun with = place(s, start + 0.8 * d, yaws, true, h);
  for (const vn::PlaceResult& p : with.results)
  {
    ASSERT_TRUE(p.wall);
    EXPECT_LT(std::abs(wrap(p.heading - h)), 0.03);
    // Measured from the mapped start end: the spot right after it.
    if (p.spot)
    {
      EXPECT_LT(std::abs(d.dot(p.position.head<2>() - start) - 0.2), 0.05);
    }
  }
  const PlaceRun without = place(s, start + 0.8 * d, yaws, false, 0.0);
  ASSERT_TRUE(without.results[0].wall);
  for (const vn::PlaceResult& p : without.results)
  {
    ASSERT_TRUE(p.wall);
    EXPECT_LT(std::abs(wrap(p.heading - without.results[0].heading)), 0.05);
  }
  // The mapped direction reversed: the other end is the start (the detector measures from it).
  const PlaceRun reversed = place(s, start + 3.2 * d, std::vector<double>(2, h), true, h + M_PI);
  for (const vn::PlaceResult& p : reversed.results)
  {
    ASSERT_TRUE(p.wall);
    EXPECT_LT(std::abs(wrap(p.heading - h - M_PI)), 0.03);
    ASSERT_TRUE(p.spot);
    EXPECT_LT(std::abs(d.dot(p.position.head<2>() - start) - (4.0 - 0.2)), 0.05);
  }
}

// Two bricks lie in layer 1; a box near the camera (the carried brick) hides the channel from
// 0.55 m to 1.15 m along it, where the second brick ends.  The old detector counted the unseen bins
// as free and put the spot on the hidden brick; the spot must lie where the free floor is seen.
TEST(PlacePipeline, NoSpotInAStretchNotSeen)
{
  const double h = 0.0;
  const Eigen::Vector2d start(0.0, 0.0);
  std::vector<rd::Body> bodies = { block("this", start, h), placed(start, h, 0.2), placed(start, h, 0.55),
                                   placed(start, h, 0.9) };
  // A plain box 0.4 m below the camera above 0.85 m along: its shadow on the floor is ~0.6 m long.
  bodies.push_back(body(uint8_t(rd::BodyType::UGV_WALL), "occluder", { 0.85, 0.0, 2.9 }, { 0.15, 0.8, 0.05 }, h));
  const rd::Scene s = rd::buildScene(bodies, "", rd::SceneConfig());
  const PlaceRun r = place(s, Eigen::Vector2d(0.85, 0.0), std::vector<double>(2, h), true, h);
  for (const vn::PlaceResult& p : r.results)
  {
    ASSERT_TRUE(p.wall);
    if (!p.spot)
      continue;
    // The third brick ends at 1.05 m: a spot must start after it, never inside the hidden stretch.
    EXPECT_GE(p.position.x() - 0.15 - 0.05, 1.05 - 0.03);
  }
}

// The ROS trial (seed 31, one UAV, t = 219 s): two RED bricks lie 0.17-0.47 m and 0.52-0.82 m
// along the channel, the UAV descends over 0.36 m carrying a RED brick (the camera 0.23 m forward
// and right of the body, the 58 deg axis along the channel, tilted 7 deg).  A leg crossing the view
// hid the first brick while the channel's start and the free floor before the brick were seen: the
// old detector let the unseen bins extend that floor into a "complete" spot at 0.2 m, on the hidden
// brick (the mission released there: it bounced).  Every complete spot must be the slot after the
// second brick, with or without the leg (place.strict_unseen; the default's memory: the next test).
TEST(PlacePipeline, CompleteSpotsOnlyAfterTheBricksDuringTheDescent)
{
  const double h = 0.0, surface = 1.7, slot = 0.821 + 0.05 + 0.15;
  const Eigen::Vector2d start(0.0, 0.0), body_xy(0.36, 0.0), cam(0.23, -0.23);
  const std::vector<rd::Body> wall = twoBrickWall(start, h);
  rd::DepthNoiseParams np;
  np.noise = false;
  int complete = 0, views = 0;
  struct Case
  {
    double tilt, above, leg;  // [rad], body above the layer [m], leg length along the channel [m]
  };
  std::vector<Case> cases;
  for (double tilt : { -0.124, 0.124 })
    for (double above : { 1.5, 1.35, 1.2 })
      cases.push_back({ tilt, above, 0.0 });
  for (double leg : { 0.06, 0.074, 0.09 })
    cases.push_back({ 0.124, 1.5, leg });
  for (const Case& c : cases)
  {
    const double zb = surface + c.above;
    rd::DepthCameraSim sim(d435(), np, 0.0, 7);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), params(true));
    pipe.setMode(placeRequest(true, h));
    cv::Mat mm(480, 848, CV_16UC1);
    bool any = false;
    for (int i = 0; i < 7; ++i)
    {
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_RED, { body_xy.x(), body_xy.y(), zb - 0.426 }, h));
      if (c.leg > 0)  // across the channel, 0.3 m below the camera: its shadow covers 0.15-0.5 m
        bodies.push_back(body(uint8_t(rd::BodyType::UGV_WALL), "leg", { 0.534, 0.0, zb - 0.38 }, { c.leg, 0.8, 0.02 }, h));
      Eigen::Isometry3d T = downCamera(Eigen::Vector3d(body_xy.x() + cam.x(), body_xy.y() + cam.y(), zb - 0.08), h + M_PI / 2);
      T.linear() = T.linear() * Eigen::AngleAxisd(c.tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (i < 5 || !p.spot || !p.complete)
        continue;
      any = true;
      EXPECT_NEAR(p.position.x(), slot, 0.05) << "tilt " << c.tilt << " body " << c.above << " m, leg " << c.leg;
    }
    if (c.leg == 0)
    {
      ++views;
      complete += any;
    }
  }
  EXPECT_GE(complete, views / 2);
}

// Over the slot the leg's shadow hides it (the camera 0.23 m ahead of the body, the leg 0.3 m below
// it): from there alone the free stretch is not seen, so no complete spot.  A flight from over the
// first brick to over the slot (one request) saw it free: the memory (place.memory) fills the hidden
// bins and the spot there is complete.
TEST(PlacePipeline, StretchHiddenUnderTheLegTakenFromEarlierFrames)
{
  const double h = 0.0, zb = 1.7 + 1.5, slot = 0.821 + 0.05 + 0.15;
  const Eigen::Vector2d start(0.0, 0.0), cam(0.23, -0.23);
  const std::vector<rd::Body> wall = twoBrickWall(start, h);
  rd::DepthNoiseParams np;
  np.noise = false;
  const auto flight = [&](const std::vector<double>& bodies_at) {
    rd::DepthCameraSim sim(d435(), np, 0.0, 7);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), params(true));
    pipe.setMode(placeRequest(true, h));
    cv::Mat mm(480, 848, CV_16UC1);
    std::vector<vn::PlaceResult> out;
    for (size_t i = 0; i < bodies_at.size(); ++i)
    {
      const double x = bodies_at[i];
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_RED, { x, 0.0, zb - 0.426 }, h));
      bodies.push_back(body(uint8_t(rd::BodyType::UGV_WALL), "leg", { x + 0.187, 0.0, zb - 0.38 }, { 0.053, 0.8, 0.02 }, h));
      Eigen::Isometry3d T = downCamera(Eigen::Vector3d(x + cam.x(), cam.y(), zb - 0.08), h + M_PI / 2);
      T.linear() = T.linear() * Eigen::AngleAxisd(0.124, Eigen::Vector3d::UnitX()).toRotationMatrix();
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      out.push_back(pipe.processDepth(mm, T, 0.2 * double(i)).place);
    }
    return out;
  };
  const std::vector<vn::PlaceResult> alone = flight(std::vector<double>(7, 1.0));
  for (size_t i = 5; i < alone.size(); ++i)
  {
    EXPECT_FALSE(alone[i].spot && alone[i].complete && std::abs(alone[i].position.x() - slot) > 0.05)
        << "frame " << i << " x " << alone[i].position.x();
  }
  EXPECT_FALSE(alone.back().spot && alone.back().complete);
  const std::vector<vn::PlaceResult> flown = flight({ 0.36, 0.36, 0.36, 0.36, 0.36, 0.5, 0.65, 0.8, 1.0, 1.0 });
  for (size_t i = 8; i < flown.size(); ++i)
  {
    ASSERT_TRUE(flown[i].spot) << "frame " << i;
    EXPECT_TRUE(flown[i].complete) << "frame " << i;
    EXPECT_NEAR(flown[i].position.x(), slot, 0.05) << "frame " << i;
  }
}

// The channel's start end hidden under the carried brick (masked: NaN depth): the wall seen begins
// at the mask's edge, which is not the start.  The old detector compared the depth image with itself
// to find the invalid pixels (OpenCV takes a matrix as equal to itself, NaN included): nothing was
// ever unseen, so the mask's edge was the "visible" start (the bench's mission views: spots 0.2 m
// late, the ROS trial's first bricks 0.12 m late).
TEST(PlacePipeline, StartUnderTheMaskIsNotVisible)
{
  const double h = 0.0;
  const Eigen::Vector2d start(0.0, 0.0);
  std::vector<rd::Body> bodies = { block("this", start, h) };
  // 0.4 m below the camera over the start: its shadow on the channel covers -0.4 .. +0.4 m
  bodies.push_back(body(uint8_t(rd::BodyType::UGV_WALL), "carried", { 0.0, 0.0, 2.9 }, { 0.2, 0.8, 0.05 }, h));
  const rd::Scene s = rd::buildScene(bodies, "", rd::SceneConfig());
  const PlaceRun r = place(s, Eigen::Vector2d(0.0, 0.0), std::vector<double>(7, h), true, h, false, 1, true);
  for (size_t i = 5; i < r.results.size(); ++i)
  {
    const vn::PlaceResult& p = r.results[i];
    ASSERT_TRUE(p.wall) << "frame " << i;
    EXPECT_FALSE(p.left_end_visible) << "frame " << i << " start at " << p.left_end.x();
    EXPECT_FALSE(p.spot && p.complete) << "frame " << i;
  }
}

// Straight down over the first brick: the floor right behind the second brick's far end lies in its
// shadow (0.07 m).  The old detector took that as the row's end not seen: the spot after it was
// incomplete and 0.07 m late.  The top's edge shows where the row ends.
TEST(PlacePipeline, RowEndSeenBesideTheBricksOwnShadow)
{
  const double h = 0.0;
  const Eigen::Vector2d start(0.0, 0.0);
  const rd::Scene s = rd::buildScene({ block("this", start, h), placed(start, h, 0.316), placed(start, h, 0.671) },
                                     "", rd::SceneConfig());
  const PlaceRun r = place(s, Eigen::Vector2d(0.36, 0.0), std::vector<double>(2, h), true, h);
  for (const vn::PlaceResult& p : r.results)
  {
    ASSERT_TRUE(p.spot);
    EXPECT_TRUE(p.complete);
    EXPECT_TRUE(p.row_end_seen);
    EXPECT_NEAR(p.position.x(), 0.821 + 0.05 + 0.15, 0.03);
  }
}

// The stereo error of the D435 (seeded): the start end of an empty channel found within 0.05 m in
// most frames (the old detector: a ~0.1 m shift from noise bins taken as bricks).
TEST(PlacePipeline, SpotUnderStereoNoise)
{
  const double h = -0.5;
  const Eigen::Vector2d start(1.0, 2.0), d = dirOf(h);
  const rd::Scene s = rd::buildScene({ block("this", start, h) }, "", rd::SceneConfig());
  const PlaceRun r = place(s, start + 1.0 * d, std::vector<double>(12, h), true, h, true, 21);
  std::vector<double> err;
  for (const vn::PlaceResult& p : r.results)
    if (p.spot && p.left_end_visible)
      err.push_back(std::abs(d.dot(p.position.head<2>() - start) - 0.2));
  ASSERT_GE(err.size(), 10u);
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 0.05);
  EXPECT_LT(err[err.size() * 9 / 10], 0.1);
}

// The same wall seen first with the bricks' end in view (camera 1.0 m further along), then from
// above it, where the carried brick hides that end: the end seen before is kept (the mission
// hovers over the spot while it descends), so the spot stays at the slot after the third brick.
TEST(PlacePipeline, BrickRowEndRememberedWhenHidden)
{
  const double h = 0.0;
  const Eigen::Vector2d start(0.0, 0.0);
  const std::vector<rd::Body> wall = { block("this", start, h), placed(start, h, 0.2), placed(start, h, 0.55),
                                       placed(start, h, 0.9) };
  rd::DepthNoiseParams np;
  np.noise = false;
  rd::DepthCameraSim sim(d435(), np, 0.0, 1);
  vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
  pipe.setMode(placeRequest(true, h));
  cv::Mat mm(480, 848, CV_16UC1);
  std::vector<vn::PlaceResult> res;
  for (int i = 0; i < 8; ++i)
  {
    const double x = i < 4 ? 1.85 : 0.85;
    std::vector<rd::Body> bodies = wall;
    bodies.push_back(body(uint8_t(rd::BodyType::UGV_WALL), "carried", { x, 0.0, 2.9 }, { 0.15, 0.8, 0.05 }, h));
    const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(x, 0.0, 3.3), h);
    sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
    res.push_back(pipe.processDepth(mm, T, 0.1 * i).place);
  }
  for (int i = 0; i < 8; ++i)
  {
    ASSERT_TRUE(res[i].spot) << "frame " << i;
    EXPECT_NEAR(res[i].position.x(), 1.05 + 0.05 + 0.15, 0.05) << "frame " << i;
  }
}

// The release check (docs/detectors.md "Place detection", "The automatic mask"): a RED brick is
// carried under the body (the depth camera 0.23 m forward and 0.23 m right of it, uav_frames.yaml)
// at the release height (brick bottom 0.25 m above the slot after two placed bricks), then let go
// onto that slot; the UAV climbs 0.3 m and looks again, the channel's start out of view.  While
// carried the brick is masked (any spot is the slot under it); once placed, its pixels see it far
// below and are uncovered: the spot moves to the next slot, complete because the end of the brick
// row before it is seen.  The old mask hid the placed brick for the rest of the request (the
// mission took every placed brick for bounced), and a spot needed the channel's start in view.
TEST(PlacePipeline, PlacedBrickSeenAfterTheRelease)
{
  const double h = 0.0, z_release = 1.7 + 0.25 + 0.526;
  const Eigen::Vector2d start(0.0, 0.0), body_xy(0.9, 0.0), cam(0.23, -0.23);
  const std::vector<rd::Body> wall = { block("this", start, h), placed(start, h, 0.2), placed(start, h, 0.55) };
  rd::DepthNoiseParams np;
  np.noise = false;
  rd::DepthCameraSim sim(d435(), np, 0.0, 1);
  vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
  pipe.setMode(placeRequest(true, h));
  cv::Mat mm(480, 848, CV_16UC1);
  int checked = 0;
  for (int i = 0; i < 10; ++i)
  {
    const bool carried = i < 6;
    const double z_body = carried ? z_release : z_release + 0.3;
    std::vector<rd::Body> bodies = wall;
    bodies.push_back(brick(rd::BodyType::BRICK_RED, { body_xy.x(), body_xy.y(), carried ? z_body - 0.426 : 1.8 }, h));
    if (i == 6)  // the check asks for the shortest brick's spot (the request keeps the mask)
    {
      vn::ModeRequest m = placeRequest(true, h);
      m.carried = vn::TYPE_GREEN;
      pipe.setMode(m);
      m.carried = vn::TYPE_RED;
      pipe.setMode(m);
    }
    const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(body_xy.x() + cam.x(), body_xy.y() + cam.y(), z_body - 0.08), h);
    sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
    const vn::DepthResult dr = pipe.processDepth(mm, T, 0.1 * i);
    const vn::PlaceResult& p = dr.place;
    if (carried)
    {
      if (p.spot)
      {
        EXPECT_NEAR(p.position.x(), 0.9, 0.05) << "frame " << i;
      }
      continue;
    }
    ++checked;
    ASSERT_TRUE(p.wall) << "frame " << i;
    EXPECT_FALSE(p.left_end_visible) << "frame " << i;
    ASSERT_TRUE(p.spot) << "frame " << i;
    EXPECT_TRUE(p.complete) << "frame " << i;
    EXPECT_NEAR(p.position.x(), 1.25, 0.05) << "frame " << i;
    EXPECT_NEAR(p.position.y(), 0.0, 0.05) << "frame " << i;
  }
  EXPECT_EQ(checked, 4);
}

// The view begins on the free floor (neither the channel's start nor a brick row end in view):
// the spot is reported but not complete (the UAV must move left to find its neighbour).
TEST(PlacePipeline, SpotWithoutAVisibleNeighbourIsIncomplete)
{
  const double h = 0.0;
  const Eigen::Vector2d start(0.0, 0.0);
  const rd::Scene s = rd::buildScene({ block("this", start, h), placed(start, h, 0.2) }, "", rd::SceneConfig());
  const PlaceRun r = place(s, Eigen::Vector2d(3.0, 0.0), std::vector<double>(2, h), true, h);
  for (const vn::PlaceResult& p : r.results)
  {
    ASSERT_TRUE(p.wall);
    EXPECT_FALSE(p.left_end_visible) << p.left_end.transpose() << " spot " << p.spot << " " << p.position.transpose();
    EXPECT_FALSE(p.complete);
  }
}

// A short strip (4 bins of 0.05 m seen) whose cross-sections step sideways by 0.03 m per bin, as
// the stereo noise does on a wall seen 1.2 m below: the fitted mid-line slopes by ~0.5 rad.  The
// refined axis must stay within the searched range around the mapped direction (the old
// refinement rotated freely: the ROS trial's detections jittered by +-0.2 rad).
TEST(PlaceChannel, RefinedAxisStaysWithinTheSearchedRange)
{
  std::vector<Eigen::Vector2d> xy;
  const double shift[4] = { -0.045, -0.015, 0.015, 0.045 };
  for (int b = 0; b < 4; ++b)
    for (double s = 0.005; s < 0.05; s += 0.01)
      for (double l = -0.15; l <= 0.15 + 1e-9; l += 0.01)
        xy.emplace_back(0.05 * b + s, l + shift[b]);
  double axis = 0, offset = 0;
  ASSERT_TRUE(vn::findStrip(xy, 0.30, 0.0, 0.1, 0.01, axis, offset, nullptr));
  EXPECT_LE(std::abs(axis), 0.1 + 1e-9);
  EXPECT_LT(std::abs(offset), 0.05);
}

// The memory's merge: a new observation replaces what was seen at the same place (within half a
// bin), entries older than the age limit are dropped, others are kept.
TEST(PlaceMemory, NewestStatePerPlaceWithinTheAgeLimit)
{
  std::vector<vn::SeenBin> seen;
  const auto bin = [](double x, bool occ, double t) {
    vn::SeenBin b;
    b.xy = Eigen::Vector2d(x, 0.0);
    b.occupied = occ;
    b.t = t;
    return b;
  };
  vn::rememberSeen(seen, { bin(0.0, false, 1.0), bin(0.05, true, 1.0) }, 1.0, 4.0, 0.05);
  ASSERT_EQ(seen.size(), 2u);
  vn::rememberSeen(seen, { bin(0.01, true, 2.0) }, 2.0, 4.0, 0.05);  // the same place, now occupied
  ASSERT_EQ(seen.size(), 2u);
  int at0 = 0;
  for (const vn::SeenBin& e : seen)
    if (e.xy.x() < 0.03)
    {
      ++at0;
      EXPECT_TRUE(e.occupied);
      EXPECT_EQ(e.t, 2.0);
    }
  EXPECT_EQ(at0, 1);
  vn::rememberSeen(seen, { bin(1.0, false, 5.5) }, 5.5, 4.0, 0.05);  // the t = 1 entry is 4.5 s old
  ASSERT_EQ(seen.size(), 2u);
  for (const vn::SeenBin& e : seen)
    EXPECT_GE(e.t, 2.0);
}


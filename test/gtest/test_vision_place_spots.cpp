// Place detection (paper Sec. 7.1) with a brick carried under the body during the descent, on
// depth images rendered by the camera simulation: the spots' errors along and across the channel
// by height and carried brick, the long brick's spot beyond the view (docs/detectors.md).
#include <gtest/gtest.h>

#include "place_test_util.h"

using namespace wall_building;
using namespace wall_building::render::test;
using namespace wall_building::vision::test::place_util;
using wall_building::vision::test::depthK;

// The descent over the spot (the carried RED brick under the body, the camera 0.23 m forward and
// right of it, tilted 10 deg toward the body, stereo noise): from the alignment height (body 1.5 m
// above the layer surface, mission.yaml place.align_above_layer) down to 1.2 m the complete spots
// of the slot after two placed bricks have a median error <= 0.05 m along and across.  Lower, the
// carried brick hides the wall's cross-section from the camera and the spots go wrong (measured:
// body at 1.1 m, incomplete spots on the first brick; at 0.9 m, "complete" spots 0.2-0.6 m off):
// the mission uses spots only above place.spot_min_height (1.2 m).  Higher, the stereo noise
// grows: at 1.8 m (the old 3.5 m place height) the median was 0.10 m along, one frame 0.6 m.
TEST(PlacePipeline, SpotsDuringTheDescentDownToTheMinimumHeight)
{
  const double h = 0.0, surface = 1.7;
  const Eigen::Vector2d start(0.0, 0.0), body_xy(0.9, 0.0), cam(0.23, -0.23);
  const std::vector<rd::Body> wall = { block("this", start, h), placed(start, h, 0.2), placed(start, h, 0.55) };
  rd::DepthNoiseParams np;
  np.noise = true;
  for (double above : { 1.5, 1.35, 1.2 })
  {
    const double zb = surface + above;
    rd::DepthCameraSim sim(d435(), np, 0.0, 7);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
    pipe.setMode(placeRequest(true, h));
    cv::Mat mm(480, 848, CV_16UC1);
    std::vector<double> along, across;
    for (int i = 0; i < 12; ++i)
    {
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_RED, { body_xy.x(), body_xy.y(), zb - 0.426 }, h));
      Eigen::Isometry3d T = downCamera(Eigen::Vector3d(body_xy.x() + cam.x(), body_xy.y() + cam.y(), zb - 0.08), h);
      T.linear() = T.linear() * Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitX()).toRotationMatrix();
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (i < 5 || !p.complete)
        continue;
      along.push_back(std::abs(p.position.x() - 0.9));
      across.push_back(std::abs(p.position.y()));
      EXPECT_LT(along.back(), 0.12) << "body " << above << " m above the layer, frame " << i;
      EXPECT_LT(across.back(), 0.08) << "body " << above << " m above the layer, frame " << i;
    }
    ASSERT_GE(along.size(), 4u) << "body " << above << " m above the layer";
    std::sort(along.begin(), along.end());
    std::sort(across.begin(), across.end());
    EXPECT_LT(along[along.size() / 2], 0.05) << "body " << above << " m above the layer";
    EXPECT_LT(across[across.size() / 2], 0.05) << "body " << above << " m above the layer";
  }
}

// A GREEN brick carried (0.6 m): two RED bricks end 0.821 m along the channel, the body 0.42-0.5 m
// before that end at the alignment height (1.5 m above the layer, the camera 0.23 m ahead, its
// 58 deg axis along the channel): the view ends ~0.81 m ahead of the body, before the spot's far
// end.  The free wall runs to the image border, so the channel continues free beyond it: the spot
// is complete (the row's end is seen) and open-ended at the slot after the second brick.  Without
// place.open_end no spot fits the view (full trial seed 31: every row stopped at its first GREEN).
TEST(PlacePipeline, LongBrickSpotOpenEndedBeyondTheView)
{
  const double h = 0.0, zb = 1.7 + 1.5, slot = 0.821 + 0.05 + 0.3;
  const Eigen::Vector2d start(0.0, 0.0), cam(0.23, -0.23);
  const std::vector<rd::Body> wall = twoBrickWall(start, h);
  rd::DepthNoiseParams np;
  np.noise = false;
  for (double open_end : { 0.25, 0.0 })
  {
    int complete = 0, frames = 0;
    for (double x : { 0.32, 0.4 })
    {
      rd::DepthCameraSim sim(d435(), np, 0.0, 7);
      vn::PipelineParams pp = params(false);
      pp.place.open_end = open_end;
      vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), pp);
      vn::ModeRequest m = placeRequest(true, h);
      m.carried = vn::TYPE_GREEN;
      pipe.setMode(m);
      cv::Mat mm(480, 848, CV_16UC1);
      for (int i = 0; i < 6; ++i)
      {
        std::vector<rd::Body> bodies = wall;
        bodies.push_back(brick(rd::BodyType::BRICK_GREEN, { x, 0.0, zb - 0.426 }, h));
        const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(x + cam.x(), cam.y(), zb - 0.08), h + M_PI / 2);
        sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
        const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
        if (i < 5)
          continue;  // the automatic mask is built from the first frames
        ++frames;
        if (!p.spot || !p.complete)
          continue;
        ++complete;
        EXPECT_TRUE(p.open_ended) << "body at " << x;
        EXPECT_NEAR(p.position.x(), slot, 0.05) << "body at " << x << ", open_end " << open_end;
      }
    }
    if (open_end > 0)
      EXPECT_EQ(complete, frames);
    else
      EXPECT_EQ(complete, 0);
  }
}

// The descent over the slot after two placed bricks carrying each colour, the D435 on its mount
// (uav_frames.yaml: 0.23 m ahead and right of the body, tilted toward its centre; stereo noise),
// the body's heading along the channel as the mission flies it (placing.py ALIGN), the brick held
// on the body's axis or 0.05 m off it toward the camera's side (the magnet takes it up to ~0.05 m
// off: full ROS trial seed 3): the complete spots' median error across the channel stays within
// 0.02 m at every height from the alignment height down to 1.25 m above the layer, along within
// 0.05 m at and above 1.35 m (the mission's spot_min_height) for RED and GREEN.
// Measured before (here): the old detector eroded the top's far edge and not its near one (the wall's
// side face shielded it): GREEN -0.052 m at 1.15 m (full ROS trial seed 33: -0.07 m).  And a BLUE
// brick held 0.04 m toward the camera shadows the wall's far edge across the whole view: no bin
// showed both edges and the strip, fitted on nothing, kept the search's best window, tilted by
// the shadow's perspective: -0.048 m at 1.5 m, -0.080 m at 1.3 m (full ROS trial seed 3: -0.088 m
// at 1.3 m, 5 of 6 BLUE bricks bounced off the channel).
TEST(PlacePipeline, SpotsUnbiasedWhateverTheCarriedBrick)
{
  const double h = 0.0, surface = 1.7;
  const Eigen::Vector2d start(0.0, 0.0);
  const std::vector<rd::Body> wall = { block("this", start, h), placed(start, h, 0.2), placed(start, h, 0.55) };
  rd::DepthNoiseParams np;
  np.noise = true;
  struct Carried
  {
    const char* name;
    rd::BodyType body;
    uint8_t type;
    double length;
  };
  for (const Carried& c : { Carried{ "RED", rd::BodyType::BRICK_RED, vn::TYPE_RED, 0.3 },
                            Carried{ "GREEN", rd::BodyType::BRICK_GREEN, vn::TYPE_GREEN, 0.6 },
                            Carried{ "BLUE", rd::BodyType::BRICK_BLUE, vn::TYPE_BLUE, 1.2 } })
    for (double held : { 0.0, -0.05 })
      for (double above : { 1.5, 1.35, 1.25 })
      {
        const std::string what = std::string(c.name) + " held " + std::to_string(held) + " m across, " +
                                 std::to_string(above) + " m above the layer";
        const double zb = surface + above, slot = 0.7 + 0.05 + 0.5 * c.length;
        rd::DepthCameraSim sim(d435(), np, 0.0, 7);
        vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
        vn::ModeRequest m = placeRequest(true, h);
        m.carried = c.type;
        pipe.setMode(m);
        cv::Mat mm(480, 848, CV_16UC1);
        std::vector<double> along, across;
        for (int i = 0; i < 16; ++i)
        {
          std::vector<rd::Body> bodies = wall;
          bodies.push_back(brick(c.body, { slot, held, zb - 0.426 }, h));
          const Eigen::Isometry3d T = d435OnBody(Eigen::Vector3d(slot, 0.0, zb), h);
          sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
          const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
          if (i < 5 || !p.complete)
            continue;  // (the automatic mask is built from the first frames)
          along.push_back(p.position.x() - slot);
          across.push_back(p.position.y());
        }
        ASSERT_GE(along.size(), 4u) << what;
        std::sort(along.begin(), along.end());
        std::sort(across.begin(), across.end());
        EXPECT_LT(std::abs(across[across.size() / 2]), 0.02) << what << ": " << across[across.size() / 2];
        if (above >= 1.35 && c.length < 1)
        {
          EXPECT_LT(std::abs(along[along.size() / 2]), 0.05) << what << ": " << along[along.size() / 2];
        }
      }
}

// Full ROS trial seed 1 (session 11): 206 place results with a wall and the left end at (0, 0, 0),
// the world origin (a strip found, but fewer than 5 of its pixels: the result was returned with
// `wall` set).  A camera sliding off a channel 10 m from the origin, at the altitudes the UAV
// flies over it: every result with a wall lies at that channel.
TEST(PlacePipeline, NoWallAtTheWorldOrigin)
{
  const double h = 0.5;
  const Eigen::Vector2d start(10.0, 5.0);
  const std::vector<rd::Body> wall = { block("this", start, h), placed(start, h, 0.2) };
  rd::DepthNoiseParams np;
  np.noise = true;
  int with_wall = 0;
  for (double z : { 3.2, 4.0, 5.0 })
  {
    rd::DepthCameraSim sim(d435(), np, 0.0, 11);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
    vn::ModeRequest m = placeRequest(true, h);
    m.carried = vn::TYPE_GREEN;
    pipe.setMode(m);
    cv::Mat mm(480, 848, CV_16UC1);
    const Eigen::Vector2d mid = start + 1.0 * dirOf(h), side(-std::sin(h), std::cos(h));
    for (int i = 0; i < 60; ++i)
    {
      const Eigen::Vector2d c = mid + (0.1 * i) * side;  // 0 .. 5.9 m beside the channel
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_GREEN, { c.x(), c.y(), z - 0.426 }, h));
      const Eigen::Vector2d cam = c + Eigen::Rotation2Dd(h) * Eigen::Vector2d(0.23, -0.23);
      Eigen::Isometry3d T = downCamera(Eigen::Vector3d(cam.x(), cam.y(), z - 0.08), h);
      T.linear() = T.linear() * Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitX()).toRotationMatrix();
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (!p.wall)
        continue;
      ++with_wall;
      EXPECT_LT((p.left_end.head<2>() - start).norm(), 4.5) << "z " << z << ", " << 0.1 * i << " m beside: left end "
                                                           << p.left_end.transpose();
      if (p.complete)
      {
        EXPECT_LT((p.position.head<2>() - start).norm(), 4.5) << "z " << z << ", " << 0.1 * i << " m beside";
      }
    }
  }
  EXPECT_GT(with_wall, 10) << with_wall;  // the channel was seen
}

// Full trial seed 2 (session 12), uav1 over channel 0: its first brick (GREEN) lay 0.13 m after
// the channel's start, three more after it up to 2.57 m.  Carrying RED 1.55 m above the layer
// from 0.6 m before the start to 1 m into the channel, the view holds the start and bricks up to
// its far edge: no free stretch (the nodelet then publishes the wall's leftmost point with weight
// 0, which the mission must not take for a free wall's left end behind it), and never a spot
// before the row's end.
TEST(PlacePipeline, NoSpotBeforeARowThatRunsBeyondTheView)
{
  const double h = 0.0, surface = 1.7, row_end = 2.57;
  const Eigen::Vector2d start(0.0, 0.0);
  std::vector<rd::Body> wall = { block("this", start, h) };
  wall.push_back(brick(rd::BodyType::BRICK_GREEN, { 0.43, 0.0, 1.8 }, h));
  wall.push_back(brick(rd::BodyType::BRICK_RED, { 0.92, 0.0, 1.8 }, h));
  wall.push_back(brick(rd::BodyType::BRICK_RED, { 1.22, 0.0, 1.8 }, h));
  wall.push_back(brick(rd::BodyType::BRICK_BLUE, { 1.97, 0.0, 1.8 }, h));
  rd::DepthNoiseParams np;
  np.noise = true;
  for (double xb : { -0.6, -0.3, 0.0, 0.3, 0.6, 1.0, 1.5 })
  {
    const double zb = surface + 1.55;
    const Eigen::Vector2d cam = Eigen::Vector2d(0.23, -0.23);
    rd::DepthCameraSim sim(d435(), np, 0.0, 7);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
    vn::ModeRequest m = placeRequest(true, h);
    m.carried = vn::TYPE_RED;
    pipe.setMode(m);
    cv::Mat mm(480, 848, CV_16UC1);
    for (int i = 0; i < 10; ++i)
    {
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_RED, { xb, 0.0, zb - 0.426 }, h));
      Eigen::Isometry3d T = downCamera(Eigen::Vector3d(xb + cam.x(), cam.y(), zb - 0.08), h);
      T.linear() = T.linear() * Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitX()).toRotationMatrix();
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (i < 5)
        continue;  // (the automatic mask is built from the first frames)
      ASSERT_TRUE(p.wall) << "body at " << xb;
      if (p.spot)
      {
        EXPECT_GT(p.position.x(), row_end + 0.1) << "body at " << xb << (p.complete ? " complete" : "");
      }
      if (xb <= 0.6)
      {
        EXPECT_FALSE(p.spot) << "body at " << xb << ": a spot at " << p.position.x();
      }
    }
  }
}

// A row with the gap an abandoned slot left (full ROS trial seed 3, channel 0: GREEN in slot 0,
// slot 1's BLUE abandoned, slot 2's RED placed 1.25 m on): the next RED's spot is after the last
// brick in view, not in the gap (the mission skips abandoned slots: the gap's own slot is never
// filled).  The mission aimed the gap spot past the gap's length; seen after the RED instead, the
// brick was let go 1.4 m beyond its slot.  The paper's leftmost free spot
// (`place.after_last_run` false) still finds the gap.
TEST(PlacePipeline, SpotAfterTheLastBrickRunPassesAnAbandonedSlotsGap)
{
  const double h = 0.0, zb = 1.7 + 1.5;
  const Eigen::Vector2d start(0.0, 0.0);
  std::vector<rd::Body> wall = { block("this", start, h), brick(rd::BodyType::BRICK_GREEN, { 0.35, 0.0, 1.8 }, h),
                                 placed(start, h, 2.1) };
  rd::DepthNoiseParams np;
  np.noise = true;
  for (bool after_last : { true, false })
  {
    rd::DepthCameraSim sim(d435(), np, 0.0, 5);
    vn::PipelineParams pp;
    pp.place.after_last_run = after_last;
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), pp);
    pipe.setMode(placeRequest(true, h));  // a RED carried
    cv::Mat mm(480, 848, CV_16UC1);
    int complete = 0;
    for (int i = 0; i < 16; ++i)
    {
      const double x = 1.6 + 0.02 * i;  // the body 0.85-0.55 m before the next slot's centre
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_RED, { x, 0.0, zb - 0.426 }, h));
      const Eigen::Isometry3d T = d435OnBody(Eigen::Vector3d(x, 0.0, zb), h);
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (i < 5 || !p.spot || !p.complete)
        continue;
      ++complete;
      if (after_last)
        EXPECT_NEAR(p.position.x(), 2.45, 0.06) << "body at " << x;
      else
        EXPECT_LT(p.position.x(), 1.9) << "body at " << x << ": the gap holds the leftmost free spot";
    }
    EXPECT_GE(complete, 5) << (after_last ? "after the last run" : "leftmost");
  }
}

// The release check after a bounced brick (full ROS trial seed 3, uav3 at 652 s, replayed with
// scripts/analysis/replay_place_view.py): channel 2, its W neighbour ending at its start on the
// camera's side, held a GREEN (0.04-0.64 m) and a BLUE
// (0.64-1.84 m, 0.07 m off the axis), the GREEN let go after them had bounced off; the body 1.47 m
// above the floor 0.07 m right of the axis, behind the slot, a RED requested.  The bricks cover most of the wall in view,
// and the 20 % lower quantile of the wall's altitudes (the old floor estimate) fell on its side
// face, 0.18 m below the floor: every bin read occupied, no spot, and the bounced brick was taken
// as placed.  The floor is the lowest level peak of the altitudes now: the spot after the BLUE.
TEST(PlacePipeline, ReleaseCheckFindsTheFloorUnderAMostlyFullRow)
{
  const double h = 0.0, zb = 1.7 + 1.47, spot = 1.84 + 0.05 + 0.15;
  const Eigen::Vector2d start(0.0, 0.0);
  const double h_prev = h + 0.5 * M_PI;  // channel 1 ends at channel 2's start, on the camera's side
  const std::vector<rd::Body> wall = { block("prev", start - 4.0 * dirOf(h_prev), h_prev), block("this", start, h),
                                       brick(rd::BodyType::BRICK_GREEN, { 0.34, 0.0, 1.8 }, h),
                                       brick(rd::BodyType::BRICK_BLUE, { 1.24, -0.07, 1.8 }, h) };
  rd::DepthNoiseParams np;
  np.noise = true;
  for (double x : { 1.45, 1.55 })
  {
    rd::DepthCameraSim sim(d435(), np, 0.0, 3);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
    pipe.setMode(placeRequest(true, h));
    cv::Mat mm(480, 848, CV_16UC1);
    std::vector<double> along;
    for (int i = 0; i < 14; ++i)
    {
      std::vector<rd::Body> bodies = wall;
      if (i < 5)  // the automatic mask: the GREEN still carried
        bodies.push_back(brick(rd::BodyType::BRICK_GREEN, { x, -0.07, zb - 0.426 }, h));
      const Eigen::Isometry3d T = d435OnBody(Eigen::Vector3d(x, -0.07, zb), h);  // (as in the trial)
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (i < 6)
        continue;
      ASSERT_TRUE(p.spot) << "body at " << x << ", frame " << i;
      if (!p.complete)
        continue;
      along.push_back(p.position.x());
      EXPECT_NEAR(p.position.x(), spot, 0.1) << "body at " << x << ", frame " << i;
      EXPECT_NEAR(p.position.z(), 1.7, 0.08) << "body at " << x << ", frame " << i << ": the layer's base";
    }
    ASSERT_GE(along.size(), 6u) << "body at " << x;
    std::sort(along.begin(), along.end());
    EXPECT_NEAR(along[along.size() / 2], spot, 0.05) << "body at " << x;
  }
}

// Full ROS trial seed 4 (session 13, replayed with replay_place_view.py): uav3 carrying a RED brick
// 0.28 m beside channel 2 (right of it), 1.4 m above its floor, the body 0.59 m along it, one RED
// brick in the row.  The carried brick's shadow covered the channel's first 0.68 m; the detector took
// the shadow's edge for the channel's start and gave complete spots 0.33 m beyond the true one;
// ALIGN settled on them and the row went one slot off.  The start next to masked depth is seen only
// with the floor seen before it (or the W neighbour crossing there): no complete spot more than
// 0.1 m off from there, and still complete spots at the mission's view point over the axis (the
// row's end 0.4 m ahead of the body, mission.yaml place.view_row_end).
TEST(PlacePipeline, NoChannelStartAtTheCarriedBricksShadowSeenFromAside)
{
  const double h = 0.0, surface = 1.7, zb = surface + 1.4;
  const Eigen::Vector2d start(0.0, 0.0);
  const std::vector<rd::Body> wall = { block("this", start, h), placed(start, h, 0.2) };
  const double spot = 0.35 + 0.05 + 0.15;  // after the RED brick (0.05-0.35 m), a RED carried
  rd::DepthNoiseParams np;
  np.noise = true;
  struct View
  {
    double along, across;
    bool complete_expected;
  };
  for (const View& v : { View{ 0.59, -0.28, false }, View{ spot - 0.2 - 0.4, 0.0, true } })
  {
    rd::DepthCameraSim sim(d435(), np, 0.0, 5);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
    vn::ModeRequest m = placeRequest(true, h);
    m.carried = vn::TYPE_RED;
    pipe.setMode(m);
    cv::Mat mm(480, 848, CV_16UC1);
    int complete = 0, off = 0;
    for (int i = 0; i < 16; ++i)
    {
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_RED, { v.along, v.across, zb - 0.426 }, h));
      const Eigen::Isometry3d T = d435OnBody(Eigen::Vector3d(v.along, v.across, zb), h);
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (i < 5 || !p.spot || !p.complete)
        continue;  // (the automatic mask is built from the first frames)
      ++complete;
      off += std::abs(p.position.x() - spot) > 0.1;
    }
    EXPECT_EQ(off, 0) << "body " << v.along << " m along, " << v.across << " m across";
    if (v.complete_expected)
    {
      EXPECT_GE(complete, 6) << "body " << v.along << " m along, " << v.across << " m across";
    }
  }
}

// Layer 2 over a full layer 1 (full ROS trial seed 2, session 14: uav1's spots for channel 0's
// first layer-2 brick 0.03-0.06 m right of the axis, 4 of 5 bricks bounced).  The channel's first
// 1.4 m hold four RED bricks in layer 1, the body 1.5 m above their tops, 0.3 m along, on the axis
// or 0.05 m either side, carrying a RED.  Each complete spot is on layer 2 (its z the layer-1 top,
// 1.9 m: the floor was taken at the wings' or lips' peak, or a layer low, in half the replayed
// frames) and the spots' median lies within 0.035 m of the axis: measured -0.031 / -0.023 /
// -0.016 m for the body at -0.05 / 0 / +0.05 m, a bias toward the camera's side that is not
// explained yet (docs/detectors.md "Layer 2"); with the strip's own axis (mapped_search_angle 0.1)
// 0.040 m for one of the three here, -0.03..-0.07 m in the trial's replays.
TEST(PlacePipeline, LayerTwoSpotsOnTheLayerOneTopsAndOnTheAxis)
{
  const double h = 0.0, surface = 1.9, zb = surface + 1.5, slot = 0.05 + 0.15;
  const Eigen::Vector2d start(0.0, 0.0);
  std::vector<rd::Body> wall = { block("this", start, h) };
  for (int k = 0; k < 4; ++k)
    wall.push_back(placed(start, h, 0.2 + 0.35 * k));
  rd::DepthNoiseParams np;
  np.noise = true;
  for (double y : { -0.05, 0.0, 0.05 })
  {
    rd::DepthCameraSim sim(d435(), np, 0.0, 11);
    vn::Pipeline pipe(depthK(), rd::OcamModel(bluefox()), vn::PipelineParams());
    vn::ModeRequest m = placeRequest(true, h);
    m.layer = 2;
    pipe.setMode(m);
    cv::Mat mm(480, 848, CV_16UC1);
    std::vector<double> across;
    for (int i = 0; i < 16; ++i)
    {
      std::vector<rd::Body> bodies = wall;
      bodies.push_back(brick(rd::BodyType::BRICK_RED, { 0.3, y, zb - 0.426 }, h));
      const Eigen::Isometry3d T = d435OnBody(Eigen::Vector3d(0.3, y, zb), h);
      sim.render(rd::buildScene(bodies, "", rd::SceneConfig()), T, mm);
      const vn::PlaceResult p = pipe.processDepth(mm, T, 0.1 * i).place;
      if (i < 5 || !p.spot || !p.complete)
        continue;  // (the automatic mask is built from the first frames)
      EXPECT_NEAR(p.position.z(), surface, 0.1) << "body " << y << " m across, frame " << i;
      // (the layer-1 tops begin 0.05 m after the channel's start: measured 0.01-0.105 m late, within
      // the RED brick's half-length)
      EXPECT_LT(std::abs(p.position.x() - slot), 0.12) << "body " << y << " m across, frame " << i;
      across.push_back(p.position.y());
    }
    ASSERT_GE(across.size(), 4u) << "body " << y << " m across";
    std::sort(across.begin(), across.end());
    EXPECT_LT(std::abs(across[across.size() / 2]), 0.035) << "body " << y << " m across: " << across[across.size() / 2];
  }
}

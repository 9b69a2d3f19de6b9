// The place detector's surface levels and the channel's cross-section over a brick row, on point
// sets built here (docs/detectors.md "The surface levels", "The channel's cross-section").
#include <random>

#include <gtest/gtest.h>

#include "wall_building/vision/place_detector.h"

namespace vn = wall_building::vision;

namespace
{
/// n altitudes around z [m], spread uniformly +-spread.
void addLevel(std::vector<float>& zs, double z, int n, double spread, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-spread, spread);
  for (int i = 0; i < n; ++i)
    zs.push_back(float(z + u(rng)));
}
}  // namespace

// Layer 1 full in view (a layer-2 request): the brick tops at 1.90 m hold most pixels, the floor's
// lips beside them at 1.70 m few, the wings' tops (1.80 m, half-way) and the side faces in
// between.  The lowest clear peak of the old histogram was the wings' (1.80 m): taken for the
// floor, the layer-1 tops lay between two levels and were dropped.
TEST(PlaceLevels, FloorUnderAFullLayerOneNotTheWingsTops)
{
  std::mt19937 rng(7);
  std::vector<float> zs;
  addLevel(zs, 1.90, 600, 0.012, rng);   // layer-1 tops
  addLevel(zs, 1.70, 60, 0.012, rng);    // floor lips
  addLevel(zs, 1.80, 200, 0.015, rng);   // wings' tops
  addLevel(zs, 1.30, 300, 0.40, rng);    // side faces, spread over 0.8 m
  const double f = vn::floorLevel(zs, 1.0, 2.5, 0.2, 1.75, 2);
  EXPECT_NEAR(f, 1.70, 0.02);
  // Without the floor in view the level comes from the expected floor: still 1.70.
  std::vector<float> tops;
  addLevel(tops, 1.90, 600, 0.012, rng);
  addLevel(tops, 1.80, 200, 0.015, rng);
  EXPECT_NEAR(vn::floorLevel(tops, 1.0, 2.5, 0.2, 1.75, 2), 1.70, 0.02);
  // An empty channel: the floor itself, the wings beside it.
  std::vector<float> empty;
  addLevel(empty, 1.70, 600, 0.012, rng);
  addLevel(empty, 1.80, 200, 0.015, rng);
  EXPECT_NEAR(vn::floorLevel(empty, 1.0, 2.5, 0.2, 1.75, 2), 1.70, 0.02);
}

// Noise-free altitudes all on one value (a synthetic scene): the comb's tooth is centred on it,
// not at the edge of the plateau of equal windows around it.
TEST(PlaceLevels, OneExactAltitude)
{
  const std::vector<float> zs(200, 1.70f);
  EXPECT_NEAR(vn::floorLevel(zs, 0.99, 2.405, 0.2, 1.605, 2), 1.70, 1e-3);
  EXPECT_TRUE(std::isnan(vn::floorLevel(zs, 2.0, 2.5, 0.2, 1.605, 2)));  // none in range
  EXPECT_TRUE(std::isnan(vn::floorLevel({}, 0.99, 2.405, 0.2, 1.605, 2)));
}

// A row of bricks (0.20 m, centred in the channel) seen from the camera beside the body, to the
// right (-l): the wall block's near lip shows, the far one (+l) hides behind the bricks.  The block
// level's edges put the mid-line 0.025 m right; the bricks' tops give the axis.
TEST(PlaceChannel, CrossSectionOverABrickRowFromTheBricksTops)
{
  std::vector<Eigen::Vector2d> xy;
  std::vector<int> levels;
  for (double s = 0.005; s < 1.5; s += 0.02)
  {
    for (double l = -0.07; l <= 0.07 + 1e-9; l += 0.02)  // the eroded top
    {
      xy.emplace_back(s, l);
      levels.push_back(1);
    }
    for (double l : { -0.14, -0.12, -0.10 })  // the near lip and floor beside the bricks
    {
      xy.emplace_back(s, l);
      levels.push_back(0);
    }
    xy.emplace_back(s, 0.09);  // the far floor gap, the lip behind the bricks hidden
    levels.push_back(0);
  }
  double axis = 0, offset = 0;
  ASSERT_TRUE(vn::findStrip(xy, 0.30, 0.0, 0.005, 0.001, axis, offset, nullptr, 0.0, &levels, 0.20));
  EXPECT_NEAR(offset, 0.0, 0.005);
  ASSERT_TRUE(vn::findStrip(xy, 0.30, 0.0, 0.005, 0.001, axis, offset, nullptr, 0.0));
  EXPECT_LT(offset, -0.015);  // (the block's edges alone: pulled toward the camera)
}

// A few returns of a wing classed as a layer's top in a bin of the floor do not make that bin's
// cross-section theirs (every bin has one here: taken as the bins' tops, no bin would be left to
// refine the strip on, and the search's 0.01 m window would stay).
TEST(PlaceChannel, StrayTopPointsDoNotMakeABrickBin)
{
  std::vector<Eigen::Vector2d> xy;
  std::vector<int> levels;
  for (double s = 0.005; s < 1.5; s += 0.02)
  {
    for (double l = -0.13; l <= 0.13 + 1e-9; l += 0.02)
    {
      xy.emplace_back(s, l + 0.03);
      levels.push_back(0);
    }
    xy.emplace_back(s, 0.03 + 0.15);  // a wing's return, at the left wing's top
    levels.push_back(1);
  }
  for (size_t i = 0; i < xy.size(); ++i)
    xy[i].y() += 0.004;
  double axis = 0, offset = 0;
  ASSERT_TRUE(vn::findStrip(xy, 0.30, 0.0, 0.005, 0.001, axis, offset, nullptr, 0.0, &levels, 0.20));
  EXPECT_NEAR(offset, 0.034, 0.002);
}

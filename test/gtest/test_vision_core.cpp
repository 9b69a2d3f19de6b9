// ROS-free detection core on data the tests build: 8x8 minimum reduction, eq. (5) against the full
// transform, the ground histogram, Alg. 1 pairs with the Fig. 8 rectangle, U and corner outlines,
// the fast white mask against cvtColor + inRange, fusion weights, eq. (6)-(7).
#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "wall_building/vision/brick_colour.h"
#include "wall_building/vision/brick_relative_pose.h"
#include "wall_building/vision/depth.h"
#include "wall_building/vision/fusion.h"
#include "wall_building/vision/shapes.h"

using namespace wall_building::vision;

namespace
{
DepthIntrinsics d435()
{
  DepthIntrinsics k;
  k.width = 848;
  k.height = 480;
  k.fx = k.fy = 424;
  k.cx = 424;
  k.cy = 240;
  return k;
}
}  // namespace

TEST(DepthReduce, MinimumValidOfEachBlock)
{
  cv::Mat d(480, 848, CV_16UC1, cv::Scalar(5000));
  d.at<uint16_t>(3, 5) = 1200;   // block (0, 0)
  d.at<uint16_t>(4, 6) = 0;      // invalid: ignored
  d(cv::Rect(8, 0, 8, 8)) = 0;   // block (1, 0) all invalid
  cv::Mat r;
  reduceMinValid(d, 8, r);
  ASSERT_EQ(r.cols, 106);
  ASSERT_EQ(r.rows, 60);
  EXPECT_FLOAT_EQ(r.at<float>(0, 0), 1.2f);
  EXPECT_FLOAT_EQ(r.at<float>(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(r.at<float>(5, 50), 5.0f);
  cv::Mat f(480, 848, CV_32FC1, cv::Scalar(NAN));
  f.at<float>(9, 9) = 2.5f;
  reduceMinValid(f, 8, r);
  EXPECT_FLOAT_EQ(r.at<float>(1, 1), 2.5f);
  EXPECT_FLOAT_EQ(r.at<float>(0, 0), 0.0f);
  EXPECT_THROW(reduceMinValid(cv::Mat(479, 848, CV_16UC1), 8, r), std::invalid_argument);
  EXPECT_THROW(reduceMinValid(cv::Mat(480, 848, CV_8UC1), 8, r), std::invalid_argument);
}

TEST(Altitude, Eq5EqualsTheFullTransform)
{
  const ReducedGeometry geo(d435(), 8);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a(-0.4, 0.4), dist(0.5, 8.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(a(rng) * 8, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a(rng), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(M_PI + a(rng), Eigen::Vector3d::UnitX())).toRotationMatrix();
    T.translation() = Eigen::Vector3d(a(rng), a(rng), 4.5);
    cv::Mat red(60, 106, CV_32FC1);
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 106; ++x)
        red.at<float>(y, x) = float(dist(rng));
    cv::Mat z;
    geo.altitudes(red, T.linear().row(2).transpose(), T.translation().z(), z);
    for (int y = 0; y < 60; y += 7)
      for (int x = 0; x < 106; x += 9)
      {
        const Eigen::Vector3d p = T * (red.at<float>(y, x) * geo.ray(x, y));
        EXPECT_NEAR(z.at<float>(y, x), p.z(), 1e-4);
      }
  }
}

TEST(Ground, AltitudeFromTheHistogram)
{
  cv::Mat z(60, 106, CV_32FC1, cv::Scalar(0.0f));  // flat ground at z = 0
  z(cv::Rect(0, 0, 60, 60)) = 1.7f;                // a wall over more than half the image
  z(cv::Rect(100, 0, 6, 10)) = NAN;
  const GroundEstimate g = estimateGround(z, 3.0, GroundParams());
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.camera_height, 3.0, 0.02);
  EXPECT_NEAR(g.ground_z, 0.0, 0.02);
  // Above 3.5 m the altimeter is combined.
  const GroundEstimate h = estimateGround(z - 2.0f, 3.0, GroundParams(), 4.0);
  EXPECT_NEAR(h.camera_height, 0.5 * (5.0 + 4.0), 0.02);
  cv::Mat none(60, 106, CV_32FC1, cv::Scalar(NAN));
  EXPECT_FALSE(estimateGround(none, 3.0, GroundParams()).valid);
}

TEST(Shapes, ParallelPairAndTheFig8Rectangle)
{
  PairParams p;
  ParallelPair out;
  const Segment a{ { 0, 0 }, { 4, 0 } }, b{ { 0.1, 0.3 }, { 3.9, 0.3 } };
  ASSERT_TRUE(parallelPair(a, b, p, out));
  EXPECT_NEAR(out.centre.x(), 2.0, 0.05);
  EXPECT_NEAR(out.centre.y(), 0.15, 0.01);
  EXPECT_NEAR(out.heading, 0.0, 1e-3);
  // Fig. 8 left: parallel at the right distance but one after the other, not opposite.
  const Segment c{ { 4.2, 0.3 }, { 8, 0.3 } };
  EXPECT_FALSE(parallelPair(a, c, p, out));
  const Segment d{ { 0, 0.6 }, { 4, 0.6 } };  // too far apart
  EXPECT_FALSE(parallelPair(a, d, p, out));
}

TEST(Shapes, UAndCornerOutlines)
{
  // A 0.6 x 0.2 brick along x centred at (1, 2), cut at x = 1.1 by the image border: U of the
  // short end at x = 0.7 and the two long sides.
  std::vector<Segment> u = { { { 1.1, 1.9 }, { 0.7, 1.9 } }, { { 0.7, 1.9 }, { 0.7, 2.1 } }, { { 0.7, 2.1 }, { 1.1, 2.1 } } };
  Eigen::Vector2d c;
  double h;
  Outline k;
  ASSERT_TRUE(partialOutline(u, 0.6, 0.2, 0.04, 0.2, false, c, h, k));
  EXPECT_EQ(k, Outline::U_SHAPE);
  EXPECT_NEAR(c.x(), 1.0, 1e-6);
  EXPECT_NEAR(c.y(), 2.0, 1e-6);
  EXPECT_NEAR(halfAngleDiff(h, 0.0), 0.0, 1e-6);
  std::vector<Segment> l = { { { 1.2, 1.9 }, { 0.7, 1.9 } }, { { 0.7, 1.9 }, { 0.7, 2.1 } } };
  EXPECT_FALSE(partialOutline(l, 0.6, 0.2, 0.04, 0.2, false, c, h, k));
  ASSERT_TRUE(partialOutline(l, 0.6, 0.2, 0.04, 0.2, true, c, h, k));
  EXPECT_EQ(k, Outline::CORNER);
  EXPECT_NEAR((c - Eigen::Vector2d(1.0, 2.0)).norm(), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(outlineWeight(Outline::WHOLE), 1.0);
  EXPECT_DOUBLE_EQ(outlineWeight(Outline::U_SHAPE), 0.5);
  EXPECT_DOUBLE_EQ(outlineWeight(Outline::CORNER), 0.25);
}

TEST(Colour, FastWhiteMaskEqualsCvtColorInRange)
{
  cv::Mat bgr(240, 320, CV_8UC3);
  cv::randu(bgr, cv::Scalar::all(0), cv::Scalar::all(256));
  bgr(cv::Rect(0, 0, 320, 120)) += cv::Scalar::all(150);  // many near-white pixels
  const HsvRange w{ 0, 180, 0, 60, 180, 255 };
  cv::Mat fast, hsv, ref;
  whiteMask(bgr, w, fast);
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(w.h_min, w.s_min, w.v_min), cv::Scalar(w.h_max, w.s_max, w.v_max), ref);
  const int diff = cv::countNonZero(fast != ref);
  EXPECT_LE(diff, bgr.total() / 1000) << diff << " pixels differ";
  EXPECT_GT(cv::countNonZero(ref), 1000);
  // One-pixel conversion against OpenCV.
  for (int i = 0; i < 2000; ++i)
  {
    const cv::Vec3b p = bgr.at<cv::Vec3b>(i % 240, (i * 7) % 320), q = hsv.at<cv::Vec3b>(i % 240, (i * 7) % 320);
    int h, s, v;
    bgrToHsv(&p[0], h, s, v);
    EXPECT_LE(std::abs(h - q[0]) % 179, 1);
    EXPECT_LE(std::abs(s - q[1]), 1);
    EXPECT_EQ(v, q[2]);
  }
  const ColourTable t;
  const uint8_t red[3] = { 30, 30, 200 }, green[3] = { 40, 170, 40 }, blue[3] = { 200, 110, 30 }, sand[3] = { 120, 170, 200 };
  EXPECT_EQ(classifyPixel(t, red), TYPE_RED);
  EXPECT_EQ(classifyPixel(t, green), TYPE_GREEN);
  EXPECT_EQ(classifyPixel(t, blue), TYPE_BLUE);
  EXPECT_EQ(classifyPixel(t, sand), TYPE_UNKNOWN);
}

TEST(Fusion, WeightedAverage)
{
  Detection c, d;
  c.type = d.type = TYPE_GREEN;
  c.position = Eigen::Vector3d(1.0, 0, 0.1);
  c.weight = 1.0;
  c.heading = 0.02;
  d.position = Eigen::Vector3d(1.1, 0, 0.1);
  d.weight = 0.25;
  d.heading = M_PI - 0.02;  // the same axis
  d.source = SOURCE_DEPTH;
  const auto f = fuseBricks({ c }, { d }, FusionParams());
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].position.x(), (1.0 + 0.25 * 1.1) / 1.25, 1e-9);
  EXPECT_NEAR(halfAngleDiff(f[0].heading, 0.0), 0.012, 1e-3);
  EXPECT_EQ(f[0].source, SOURCE_FUSED);
  d.position.x() = 2.0;  // too far: both kept
  EXPECT_EQ(fuseBricks({ c }, { d }, FusionParams()).size(), 2u);
}

TEST(RelativePose, ATrackStartsOnlyOnABrickTheColourCameraSaw)
{
  // Full trial seed 33: in a packed stack the depth camera finds "bricks" of the wanted length
  // that are other colours; uav1 aligned with them and broke off the descent 0.4-1.35 m away.
  BrickRelativePose t;
  Detection fake, blue;
  fake.type = blue.type = TYPE_BLUE;
  fake.source = SOURCE_DEPTH;
  fake.position = Eigen::Vector3d(0.2, 0.0, 0.1);
  blue.source = SOURCE_COLOUR;
  blue.position = Eigen::Vector3d(2.0, 0.0, 0.1);
  EXPECT_EQ(t.track({ fake }, TYPE_BLUE, Eigen::Vector2d::Zero(), 0.5), -1);
  EXPECT_FALSE(t.tracking());
  EXPECT_EQ(t.track({ fake, blue }, TYPE_BLUE, Eigen::Vector2d::Zero(), 0.5), 1);
  // once tracking, a depth-only detection continues it (the colour fails close to the brick)
  Detection near = fake;
  near.position = Eigen::Vector3d(2.1, 0.05, 0.1);
  EXPECT_EQ(t.track({ fake, near }, TYPE_BLUE, Eigen::Vector2d::Zero(), 0.5), 1);
  EXPECT_NEAR(t.brick().x(), 2.1, 1e-12);
  // ... but only near where the colour camera last saw it: depth-only "bricks" 0.4 m apart, each
  // within the gate of the last, do not walk the track along a packed stack (session 10)
  for (double x : { 2.45, 2.8, 3.2 })
  {
    Detection step = fake;
    step.position = Eigen::Vector3d(x, 0.0, 0.1);
    t.track({ step }, TYPE_BLUE, Eigen::Vector2d::Zero(), 0.5);
  }
  EXPECT_LT(std::abs(t.brick().x() - 2.0), 0.5);
  // a colour detection moves the anchor with it (GPS drift, a brick seen better)
  Detection seen = blue;
  seen.position = Eigen::Vector3d(2.3, 0.0, 0.1);
  EXPECT_EQ(t.track({ seen }, TYPE_BLUE, Eigen::Vector2d::Zero(), 0.5), 0);
  near.position = Eigen::Vector3d(2.7, 0.0, 0.1);
  EXPECT_EQ(t.track({ near }, TYPE_BLUE, Eigen::Vector2d::Zero(), 0.5), 0);
  Detection fused = fake;
  fused.source = SOURCE_FUSED;
  t.reset();
  EXPECT_EQ(t.track({ fused }, TYPE_BLUE, Eigen::Vector2d::Zero(), 0.5), 0);
}

TEST(RelativePose, Eq6AmbiguityAndEq7)
{
  BrickRelativePose t;
  EXPECT_NEAR(t.selectHeading(0.1), 0.1, 1e-12);
  // The detector reports headings mod pi: 0.1 + pi - 0.05 is the same axis, flipped back.
  EXPECT_NEAR(t.selectHeading(wrapHalf(0.15 + M_PI)), 0.15, 1e-9);
  EXPECT_NEAR(t.selectHeading(0.15 + M_PI), 0.15, 1e-9);
  const Eigen::Vector3d r = BrickRelativePose::relative({ 1, 2, 1.0 }, { 1, 1, 0.1 }, M_PI / 2);
  EXPECT_NEAR(r.x(), 1.0, 1e-12);  // the UAV is 1 m along the brick's +x (world +y)
  EXPECT_NEAR(r.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.z(), 0.9, 1e-12);
}

// Fish-eye colour renderer: plate corners at the analytic OCam pixel within 1 px, screen rectangles
// never cut a box (equal to the exhaustive render), colours inside the paper's HSV Table 1 ranges,
// black beyond the lens circle, the brightness gain.
#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "render_test_util.h"
#include "wall_building/render/fisheye_renderer.h"

using namespace wall_building::render;
using namespace wall_building::render::test;

namespace
{
FisheyeParams quiet()
{
  FisheyeParams p;
  p.noise_sigma = 0.0;
  return p;
}

cv::Mat whiteMask(const cv::Mat& bgr)
{
  cv::Mat m(bgr.size(), CV_8UC1);
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c)
    {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      m.at<uint8_t>(r, c) = std::min(p[0], std::min(p[1], p[2])) > 225 ? 255 : 0;
    }
  return m;
}
}  // namespace

TEST(FisheyeRenderer, PlateCornersLandAtTheOcamPixel)
{
  const OcamModel model(bluefox());
  FisheyeRenderer r(model, quiet(), 1);
  cv::Mat img(480, 752, CV_8UC3);
  struct Case
  {
    Eigen::Vector3d brick;
    double yaw, cam_yaw, height;
  };
  const Case cases[] = { { { 0, 0, 0.1 }, 0.0, 0.0, 1.2 },   { { 0.4, 0.3, 0.1 }, 0.4, 0.2, 1.2 },
                         { { 0.9, -0.7, 0.1 }, -0.3, 1.0, 1.5 }, { { -0.2, 0.3, 0.1 }, 1.2, 0.0, 0.7 },
                         { { 1.3, 0.1, 0.1 }, 0.2, 0.0, 1.0 } };
  for (const Case& cs : cases)
  {
    const Body b = brick(BodyType::BRICK_RED, cs.brick, cs.yaw);
    const Scene s = buildScene({ b }, "", SceneConfig());
    const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(0, 0, cs.height), cs.cam_yaw);
    r.render(s, T, img);
    const cv::Mat mask = whiteMask(img);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    ASSERT_EQ(contours.size(), 1u);
    std::vector<cv::Point> quad;
    cv::approxPolyDP(contours[0], quad, 2.0, true);
    ASSERT_EQ(quad.size(), 4u);
    std::vector<cv::Point2f> corners(quad.begin(), quad.end());
    cv::Mat grey;
    mask.convertTo(grey, CV_32F, 1.0 / 255);
    cv::cornerSubPix(grey, corners, cv::Size(4, 4), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.01));
    // Analytic corners of the plate's top face: 0.20 x 0.15 m, 6 mm above the brick top.
    const Eigen::Isometry3d cam_T_world = T.inverse();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(cs.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (int k = 0; k < 4; ++k)
    {
      const Eigen::Vector3d corner =
          cs.brick + R * Eigen::Vector3d((k & 1 ? 0.1 : -0.1), (k & 2 ? 0.075 : -0.075), 0.1 + PLATE_THICKNESS);
      double row, col;
      ASSERT_TRUE(model.rayToPixel(cam_T_world * corner, row, col));
      double best = INFINITY;
      for (const auto& c : corners)
        best = std::min(best, std::hypot(c.x - col, c.y - row));
      EXPECT_LT(best, 1.0) << "corner " << k << " at (" << row << ", " << col << ") brick " << cs.brick.transpose();
    }
  }
}

TEST(FisheyeRenderer, RectanglesNeverCutABox)
{
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  const OcamModel model(bluefox());
  FisheyeRenderer fast(model, quiet(), 2), full(model, quiet(), 2);
  full.setExhaustive(true);
  SceneConfig cfg;  // the own UAV's legs and gripper (cached by `fast`, ray-cast by `full`)
  cfg.feet = { { 0.25, 0.25, -0.42 }, { 0.25, -0.25, -0.42 }, { -0.25, 0.25, -0.42 }, { -0.25, -0.25, -0.42 } };
  cfg.leg_tops = { { 0.1, 0.1, -0.05 }, { 0.1, -0.1, -0.05 }, { -0.1, 0.1, -0.05 }, { -0.1, -0.1, -0.05 } };
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.linear() = matrixFromRpy(M_PI, 0.0, -M_PI / 2);
  mount.translation() = Eigen::Vector3d(0.05, 0.17, -0.10);
  cv::Mat a(480, 752, CV_8UC3), b(480, 752, CV_8UC3);
  for (int trial = 0; trial < 6; ++trial)
  {
    std::vector<Body> bodies;
    for (int i = 0; i < 40; ++i)
    {
      const double spread = i < 10 ? 1.0 : 8.0;  // some near, some out at the horizon
      Body bd = body(uint8_t(i % 3 ? BodyType::BRICK_GREEN : BodyType::UAV_WALL), "b",
                     Eigen::Vector3d(spread * U(rng), spread * U(rng), 0.4 + 0.8 * std::abs(U(rng))),
                     Eigen::Vector3d(0.1 + 2 * std::abs(U(rng)), 0.1 + 0.5 * std::abs(U(rng)), 0.1 + 1.5 * std::abs(U(rng))));
      bd.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI * U(rng), Eigen::Vector3d(U(rng), U(rng), 1).normalized()));
      bodies.push_back(bd);
    }
    bodies.push_back(body(uint8_t(BodyType::UAV_WALL_WING), "wing", Eigen::Vector3d(0.3, 0.1, 0.5),
                          Eigen::Vector3d(3, 0.2, 0.01), 0.5));
    Body self = body(uint8_t(BodyType::UAV), "uav1", Eigen::Vector3d(0.5 * U(rng), 0.5 * U(rng), 1.1 + 0.5 * std::abs(U(rng))),
                     Eigen::Vector3d(0.65, 0.65, 0.45), M_PI * U(rng));
    self.orientation = self.orientation * Eigen::AngleAxisd(0.3 * U(rng), Eigen::Vector3d::UnitX());
    bodies.push_back(self);
    bodies.push_back(body(uint8_t(BodyType::UAV), "uav2", Eigen::Vector3d(U(rng), U(rng), 1.5), Eigen::Vector3d(0.65, 0.65, 0.45)));
    const Scene s = buildScene(bodies, "uav1", cfg);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = self.orientation.toRotationMatrix();
    T.translation() = self.position;
    T = T * mount;
    const int builds = fast.selfCacheBuilds();
    for (int frame = 0; frame < 2; ++frame)  // the second frame reuses the cached self image
    {
      fast.render(s, T, a);
      full.render(s, T, b);
      cv::Mat diff;
      cv::absdiff(a, b, diff);
      EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "trial " << trial << " frame " << frame;
    }
    EXPECT_LE(fast.selfCacheBuilds(), builds + 1);
  }
  EXPECT_EQ(fast.selfCacheBuilds(), 1);  // the mount never changed: built once for all poses
}

TEST(FisheyeRenderer, MatchesRayCaster)
{
  // Unshaded boxes in unique colours (b > 230: never sand): every pixel's colour tells which box
  // its ray hits first; compare with ray casting the model's pixel rays against every box.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  const OcamModel model(bluefox());
  FisheyeParams fp = quiet();
  fp.ambient = 1.0;
  FisheyeRenderer r(model, fp, 5);
  cv::Mat img(480, 752, CV_8UC3);
  for (int trial = 0; trial < 4; ++trial)
  {
    Scene s;
    for (int i = 0; i < 30; ++i)
    {
      Box b;
      b.centre = Eigen::Vector3d((i < 8 ? 0.8 : 5.0) * U(rng), (i < 8 ? 0.8 : 5.0) * U(rng), 0.3 + 0.5 * std::abs(U(rng)));
      b.rotation = Eigen::AngleAxisd(M_PI * U(rng), Eigen::Vector3d(U(rng), U(rng), 1).normalized()).toRotationMatrix();
      b.half = Eigen::Vector3d(0.05 + 0.5 * std::abs(U(rng)), 0.05 + 0.3 * std::abs(U(rng)), 0.05 + 0.3 * std::abs(U(rng)));
      b.colour = Colour{ float(231 + i % 20), float(7 * i % 200), float(50 + 6 * i) };
      s.boxes.push_back(b);
    }
    Eigen::Isometry3d T = downCamera(Eigen::Vector3d(0.3 * U(rng), 0.3 * U(rng), 1.3 + 0.3 * U(rng)), M_PI * U(rng));
    T.linear() = T.linear() * Eigen::AngleAxisd(0.4 * U(rng), Eigen::Vector3d::UnitY()).toRotationMatrix();
    if (trial == 3)  // grasping: the camera 0.2 m above a blue brick (top at 0.2 m), off its centre
    {
      s.boxes.resize(1);
      s.boxes[0].centre = Eigen::Vector3d(0.05, 0.03, 0.1);
      s.boxes[0].rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      s.boxes[0].half = Eigen::Vector3d(0.6, 0.1, 0.1);
      T = downCamera(Eigen::Vector3d(0, 0, 0.4), 0.2);
    }
    r.render(s, T, img);
    int bad = 0, n = 0;
    for (int row = 0; row < 480; row += 2)
      for (int col = 0; col < 752; col += 2)
      {
        if (!r.inLens(row, col))
          continue;
        const Eigen::Vector3d d = T.linear() * model.pixelToRay(row, col);
        double best = d.z() < 0 ? -T.translation().z() / d.z() : INFINITY;
        int hit = -1;
        for (size_t k = 0; k < s.boxes.size(); ++k)
        {
          const double t = slab(s.boxes[k], T.translation(), d);
          if (t < best)
          {
            best = t;
            hit = int(k);
          }
        }
        const cv::Vec3b p = img.at<cv::Vec3b>(row, col);
        const bool ok = hit < 0 ? p[0] <= 230 || !std::isfinite(best)
                                : p == cv::Vec3b(uint8_t(231 + hit % 20), uint8_t(7 * hit % 200), uint8_t(50 + 6 * hit));
        bad += !ok;
        ++n;
      }
    EXPECT_LT(double(bad) / n, 2e-3) << "trial " << trial << ": " << bad << " of " << n;
  }
}

TEST(FisheyeRenderer, ColoursAreInsideThePaperHsvRanges)
{
  const OcamModel model(bluefox());
  FisheyeRenderer r(model, FisheyeParams(), 3);  // with sensor noise
  std::vector<Body> bodies = { brick(BodyType::BRICK_RED, { 0.6, 0, 0.1 }), brick(BodyType::BRICK_GREEN, { 0, 0.6, 0.1 }),
                               brick(BodyType::BRICK_BLUE, { -0.8, 0, 0.1 }, M_PI / 2),
                               brick(BodyType::BRICK_ORANGE, { 0, -0.8, 0.1 }) };
  const Scene s = buildScene(bodies, "", SceneConfig());
  const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(0, 0, 2.0));
  cv::Mat img(480, 752, CV_8UC3), hsv;
  r.render(s, T, img);
  cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
  auto at = [&](const Eigen::Vector3d& w) {
    double row, col;
    EXPECT_TRUE(model.rayToPixel(T.inverse() * w, row, col));
    return hsv.at<cv::Vec3b>(int(std::lround(row)), int(std::lround(col)));
  };
  auto in = [](const cv::Vec3b& p, int h0, int h1, int s0, int s1, int v0, int v1) {
    return p[0] >= h0 && p[0] <= h1 && p[1] >= s0 && p[1] <= s1 && p[2] >= v0 && p[2] <= v1;
  };
  // Brick tops beside the plate, plates, sand (Table 1: white S <= 60, V >= 180; red H 0-8 or 160-180,
  // S >= 70, V >= 80; green H 44-80, S, V >= 60; blue H 80-130, S, V >= 60).
  const cv::Vec3b red = at({ 0.6 + 0.13, 0, 0.2 }), green = at({ 0.2, 0.6, 0.2 }), blue = at({ -0.8, 0.45, 0.2 });
  EXPECT_TRUE(in(red, 0, 8, 70, 255, 80, 255) || in(red, 160, 180, 70, 255, 80, 255)) << red;
  EXPECT_TRUE(in(green, 44, 80, 60, 255, 60, 255)) << green;
  EXPECT_TRUE(in(blue, 80, 130, 60, 255, 60, 255)) << blue;
  const cv::Vec3b orange = at({ 0.4, -0.8, 0.2 });
  EXPECT_TRUE(in(orange, 9, 25, 150, 255, 150, 255)) << orange;  // not in Table 1: its own hue
  for (const Eigen::Vector3d& p : { Eigen::Vector3d(0.6, 0, 0.206), Eigen::Vector3d(0, 0.6, 0.206) })
    EXPECT_TRUE(in(at(p), 0, 180, 0, 60, 180, 255)) << at(p);
  int sand = 0, confused = 0;
  for (double x = -1.5; x <= 1.5; x += 0.05)
    for (double y = 1.2; y <= 2.0; y += 0.05)
    {
      const cv::Vec3b p = at({ x, y, 0 });
      ++sand;
      confused += in(p, 0, 180, 0, 60, 180, 255) || in(p, 0, 8, 70, 255, 80, 255) || in(p, 44, 130, 60, 255, 60, 255);
    }
  EXPECT_EQ(confused, 0) << "of " << sand << " sand pixels";
}

TEST(FisheyeRenderer, BlackBeyondTheLensCircleAndBrightnessGain)
{
  const OcamModel model(bluefox());
  FisheyeParams dim = quiet(), bright = quiet();
  dim.brightness = 0.8;
  bright.brightness = 1.1;
  FisheyeRenderer a(model, dim, 1), b(model, bright, 1);
  cv::Mat ia(480, 752, CV_8UC3), ib(480, 752, CV_8UC3);
  const Eigen::Isometry3d T = downCamera(Eigen::Vector3d(0, 0, 3.0));
  a.render(Scene(), T, ia);
  b.render(Scene(), T, ib);
  int outside = 0;
  for (int row = 0; row < 480; row += 3)
    for (int col = 0; col < 752; col += 3)
    {
      const bool lens = model.offAxisAngle(row, col) <= 92.5 * M_PI / 180;
      EXPECT_EQ(a.inLens(row, col), lens);
      const cv::Vec3b p = ia.at<cv::Vec3b>(row, col);
      if (!lens)
      {
        ++outside;
        EXPECT_EQ(p, cv::Vec3b(0, 0, 0));
      }
      else
        EXPECT_GT(p[2], 0);
    }
  EXPECT_GT(outside, 100);  // the image corners lie beyond the 185 deg circle
  const double ma = cv::mean(ia)[1], mb = cv::mean(ib)[1];
  EXPECT_NEAR(mb / ma, 1.1 / 0.8, 0.03);
}

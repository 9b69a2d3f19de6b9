// Depth noise: RMS at 1, 2 and 4.5 m within 10 % of z^2 subpixel / (f B), spatial correlation,
// left invalid band, occlusion shadows, dropouts, range limits, seeding, wing visibility.
#include <random>

#include <gtest/gtest.h>

#include "render_test_util.h"
#include "wall_building/render/depth_camera.h"

using namespace wall_building::render;
using namespace wall_building::render::test;

namespace
{
DepthNoiseParams clean()
{
  DepthNoiseParams p;
  p.noise = false;
  p.left_band = false;
  p.occlusion_shadows = false;
  return p;
}

/// Flat inverse-depth image at z [m].
cv::Mat flat(double z)
{
  return cv::Mat(480, 848, CV_32FC1, cv::Scalar(1.0 / z));
}
}  // namespace

TEST(DepthNoise, RmsFollowsTheStereoModel)
{
  DepthNoiseParams p;
  p.dropout_fraction = 0.0;
  p.occlusion_shadows = false;
  DepthNoise noise(848, 480, 424.0, p, 11);
  EXPECT_NEAR(noise.rms(4.5), 0.60, 0.01);  // the paper's outdoor figure at 4.5 m
  cv::Mat mm(480, 848, CV_16UC1);
  for (double z : { 1.0, 2.0, 4.5 })
  {
    double sum2 = 0;
    long n = 0;
    for (int frame = 0; frame < 10; ++frame)
    {
      noise.apply(flat(z), mm);
      for (int v = 0; v < 480; ++v)
        for (int u = 0; u < 848; ++u)
          if (const uint16_t d = mm.at<uint16_t>(v, u))
          {
            sum2 += (d * 1e-3 - z) * (d * 1e-3 - z);
            ++n;
          }
    }
    ASSERT_GT(n, 0);
    const double rms = std::sqrt(sum2 / n);
    EXPECT_NEAR(rms / noise.rms(z), 1.0, 0.10) << "z " << z << " rms " << rms << " model " << noise.rms(z);
  }
}

TEST(DepthNoise, IsSpatiallyCorrelated)
{
  DepthNoiseParams p;
  p.dropout_fraction = 0.0;
  p.left_band = false;
  p.occlusion_shadows = false;
  DepthNoise noise(848, 480, 424.0, p, 5);
  cv::Mat mm(480, 848, CV_16UC1);
  noise.apply(flat(3.0), mm);
  auto corr = [&](int du) {
    double sab = 0, saa = 0, sbb = 0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u + du < 848; ++u)
      {
        const double a = mm.at<uint16_t>(v, u) * 1e-3 - 3.0, b = mm.at<uint16_t>(v, u + du) * 1e-3 - 3.0;
        sab += a * b;
        saa += a * a;
        sbb += b * b;
      }
    return sab / std::sqrt(saa * sbb);
  };
  EXPECT_GT(corr(1), 0.8);   // neighbours move together: not per-pixel white noise
  EXPECT_LT(std::abs(corr(40)), 0.1);
}

TEST(DepthNoise, LeftBandIsFBOverZWide)
{
  DepthNoiseParams p = clean();
  p.left_band = true;
  DepthNoise noise(848, 480, 424.0, p, 1);
  cv::Mat mm(480, 848, CV_16UC1);
  noise.apply(flat(2.0), mm);  // f B / z = 10.6 px
  for (int v : { 0, 240, 479 })
  {
    for (int u = 0; u <= 10; ++u)
      EXPECT_EQ(mm.at<uint16_t>(v, u), 0) << u;
    EXPECT_EQ(mm.at<uint16_t>(v, 11), 2000);
  }
}

TEST(DepthNoise, OcclusionShadowLeftOfANearEdge)
{
  // A thin plate 1 m below the camera over the ground at 3 m, its left edge at x = -0.6 m.
  std::vector<Body> bodies = { body(uint8_t(BodyType::UAV_WALL), "table", Eigen::Vector3d(-0.4, 0, 1.975),
                                    Eigen::Vector3d(0.4, 2.0, 0.05)) };
  const Scene s = buildScene(bodies, "", SceneConfig());
  DepthNoiseParams p = clean();
  p.occlusion_shadows = true;
  DepthCameraSim cam(d435(), p, 1.0, 1);
  cv::Mat mm(480, 848, CV_16UC1);
  cam.render(s, downCamera(Eigen::Vector3d(0, 0, 3.0)), mm);
  // The right imager (50 mm to the right) cannot see the ground for f B (1/1 - 1/3) = 14.1 px
  // left of the plate's edge at u = 169.6.
  EXPECT_EQ(mm.at<uint16_t>(240, 150), 3000);
  EXPECT_EQ(mm.at<uint16_t>(240, 156), 3000);
  for (int u = 157; u <= 169; ++u)
    EXPECT_EQ(mm.at<uint16_t>(240, u), 0) << u;
  EXPECT_EQ(mm.at<uint16_t>(240, 175), 1000);
  EXPECT_EQ(mm.at<uint16_t>(240, 700), 3000);  // right of the camera: no shadow there
}

TEST(DepthNoise, OcclusionShadowsOfARowAreTheDefinition)
{
  // Against the definition, brute force: hidden iff some pixel to the right has its right-image
  // column more than half a pixel left of this one's.  Widths around the 4-column blocks, steps
  // of every size, surfaces missing (1e30).
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> col(-50.0f, 900.0f);
  for (int w : { 1, 2, 3, 4, 5, 7, 8, 9, 13, 64, 847, 848 })
    for (int trial = 0; trial < 20; ++trial)
    {
      std::vector<float> rr(w), z(w), out(w);
      for (int u = 0; u < w; ++u)
      {
        rr[u] = trial % 5 == 0 ? float(u) - 0.25f * float(u % 3) : (rng() % 7 == 0 ? 1e30f : col(rng));
        z[u] = out[u] = 1.0f + float(u);
      }
      DepthNoise::occlusionShadows(rr.data(), out.data(), w, 1e30f);
      for (int u = 0; u < w; ++u)
      {
        bool hidden = false;
        for (int v = u + 1; v < w; ++v)
          hidden = hidden || rr[u] > rr[v] + 0.5f;
        EXPECT_EQ(out[u], hidden ? 0.0f : z[u]) << "w " << w << " u " << u << " trial " << trial;
      }
    }
}

TEST(DepthNoise, DropoutsAndRangeLimits)
{
  DepthNoiseParams p = clean();
  p.noise = true;
  p.subpixel = 0.0;
  p.dropout_fraction = 0.05;
  DepthNoise noise(848, 480, 424.0, p, 2);
  cv::Mat mm(480, 848, CV_16UC1);
  noise.apply(flat(2.0), mm);
  EXPECT_NEAR(1.0 - cv::countNonZero(mm) / double(848 * 480), 0.05, 0.01);
  DepthNoise ideal(848, 480, 424.0, clean(), 2);
  ideal.apply(flat(0.15), mm);
  EXPECT_EQ(cv::countNonZero(mm), 0);  // below the 0.17 m minimum range
  ideal.apply(flat(10.5), mm);
  EXPECT_EQ(cv::countNonZero(mm), 0);  // beyond 10 m
  ideal.apply(flat(9.5), mm);
  EXPECT_EQ(cv::countNonZero(mm), 848 * 480);
  ideal.apply(cv::Mat(480, 848, CV_32FC1, cv::Scalar(0)), mm);  // nothing in view (sky)
  EXPECT_EQ(cv::countNonZero(mm), 0);
  // With the stereo noise a surface just inside the minimum range (a landing leg) is never
  // reported below it: the limits hold for the measured depth (rostest sim_cameras failed once
  // on a value under 170 mm, session 10)
  DepthNoiseParams q = clean();
  q.noise = true;
  q.subpixel = 0.5;
  DepthNoise near(848, 480, 424.0, q, 3);
  near.apply(flat(0.1705), mm);
  double lo = 0, hi = 0;
  cv::minMaxLoc(mm, &lo, &hi, nullptr, nullptr, mm > 0);
  EXPECT_GT(cv::countNonZero(mm), 0);
  EXPECT_GE(lo, 170.0);
}

TEST(DepthNoise, SeededAndRepeatable)
{
  DepthNoiseParams p;
  DepthNoise a(848, 480, 424.0, p, 7), b(848, 480, 424.0, p, 7), c(848, 480, 424.0, p, 8);
  cv::Mat ma(480, 848, CV_16UC1), mb(480, 848, CV_16UC1), mc(480, 848, CV_16UC1);
  a.apply(flat(3.0), ma);
  b.apply(flat(3.0), mb);
  c.apply(flat(3.0), mc);
  EXPECT_EQ(cv::countNonZero(ma != mb), 0);
  EXPECT_GT(cv::countNonZero(ma != mc), 1000);
}

TEST(DepthNoise, WingsAreSeenWithTheirProbability)
{
  std::vector<Body> bodies = { body(uint8_t(BodyType::UAV_WALL_WING), "wing", Eigen::Vector3d(0, 0, 1.0),
                                    Eigen::Vector3d(2, 2, 0.01)) };
  const Scene s = buildScene(bodies, "", SceneConfig());
  DepthCameraSim cam(d435(), clean(), 0.3, 4);
  cv::Mat mm(480, 848, CV_16UC1);
  int seen = 0;
  const int frames = 300;
  for (int i = 0; i < frames; ++i)
  {
    cam.render(s, downCamera(Eigen::Vector3d(0, 0, 3)), mm);
    seen += mm.at<uint16_t>(240, 424) < 2500;
  }
  EXPECT_NEAR(seen / double(frames), 0.3, 0.08);
}

TEST(DepthNoise, RejectsBadParameters)
{
  DepthNoiseParams p;
  p.subpixel = -1;
  EXPECT_THROW(DepthNoise(848, 480, 424, p, 1), std::invalid_argument);
  p = DepthNoiseParams();
  p.max_range = 0.1;
  EXPECT_THROW(DepthNoise(848, 480, 424, p, 1), std::invalid_argument);
  p = DepthNoiseParams();
  p.correlation_px = 0;
  EXPECT_THROW(DepthNoise(848, 480, 424, p, 1), std::invalid_argument);
}

TEST(DepthNoise, NormalQuantile)
{
  EXPECT_NEAR(normalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-9);
  EXPECT_NEAR(normalQuantile(0.001), -3.090232306167813, 1e-9);
  EXPECT_NEAR(normalQuantile(1e-6), -4.753424308822899, 1e-8);
}

// OCamCalib model: world2cam inverts cam2world (< 0.1 px), axis and field of view, the CameraInfo
// D vector round trip, the shipped invpol of config/bluefox_ocam.yaml, rejected parameters.
#include <gtest/gtest.h>

#include "render_test_util.h"

using namespace wall_building::render;
using namespace wall_building::render::test;

TEST(OcamModel, RoundTripBelowATenthOfAPixel)
{
  const OcamModel m(bluefox());
  EXPECT_LT(m.roundTripError(1), 0.1);
  EXPECT_GE(m.params().invpol.size(), 5u);
}

TEST(OcamModel, ShippedInverseMatches)
{
  // invpol of config/bluefox_ocam.yaml (scripts/ocam_invpol.py); keep the two in sync.
  OcamParams p = bluefox();
  p.invpol = { 388.56090356638066, 220.92945417723035, -11.113308445566636, 20.756421669480183, -25.572256674685704,
               -85.97672978124899, -70.00674615043943, -23.491786548557855, -2.775308473023786 };
  EXPECT_LT(OcamModel(p).roundTripError(1), 0.1);
  // The source calibration's own invpol (ctu-mrs uvdar_gazebo_plugin ocam.yaml) agrees with it.
  OcamParams q = bluefox();
  q.invpol = { 388.557547, 220.910537, -10.127377, 31.174444, 16.299989, 0.874110, 31.882430, 44.770601, 21.586002,
               3.593416 };
  const OcamModel a(p), b(q);
  double worst = 0;
  for (double deg = 0; deg <= 92.5; deg += 0.5)
  {
    const double t = deg * M_PI / 180;
    double r1, c1, r2, c2;
    ASSERT_TRUE(a.rayToPixel(Eigen::Vector3d(std::sin(t) * 0.6, std::sin(t) * 0.8, std::cos(t)), r1, c1));
    ASSERT_TRUE(b.rayToPixel(Eigen::Vector3d(std::sin(t) * 0.6, std::sin(t) * 0.8, std::cos(t)), r2, c2));
    worst = std::max(worst, std::hypot(r1 - r2, c1 - c2));
  }
  EXPECT_LT(worst, 0.1);
}

TEST(OcamModel, AxisAndFieldOfView)
{
  const OcamModel m(bluefox());
  const auto& p = m.params();
  const Eigen::Vector3d axis = m.pixelToRay(p.xc, p.yc);
  EXPECT_NEAR(axis.z(), 1.0, 1e-9);  // the distortion centre looks along the optical axis
  double row, col;
  ASSERT_TRUE(m.rayToPixel(Eigen::Vector3d(0, 0, 2), row, col));
  EXPECT_NEAR(row, p.xc, 1e-9);
  EXPECT_NEAR(col, p.yc, 1e-9);
  // Optical x is image right (columns), y image down (rows).
  ASSERT_TRUE(m.rayToPixel(Eigen::Vector3d(0.1, 0, 1), row, col));
  EXPECT_GT(col, p.yc + 10);
  EXPECT_NEAR(row, p.xc, 0.1);
  ASSERT_TRUE(m.rayToPixel(Eigen::Vector3d(0, 0.1, 1), row, col));
  EXPECT_GT(row, p.xc + 10);
  // Near the centre the model is a pinhole with f = -pol[0].
  EXPECT_NEAR(col - p.yc, 0.0, 0.1);
  EXPECT_NEAR(row - p.xc, 0.1 * 259.5395, 0.5);
  // 185 deg: 92 deg off the axis projects (just beyond the right image border), 93 deg does not.
  const double a92 = 92 * M_PI / 180, a93 = 93 * M_PI / 180;
  EXPECT_TRUE(m.rayToPixel(Eigen::Vector3d(std::sin(a92), 0, std::cos(a92)), row, col));
  EXPECT_GT(col, 740);
  EXPECT_LT(col, 780);
  EXPECT_FALSE(m.rayToPixel(Eigen::Vector3d(std::sin(a93), 0, std::cos(a93)), row, col));
  EXPECT_FALSE(m.rayToPixel(Eigen::Vector3d(0, 0, -1), row, col));
}

TEST(OcamModel, CameraInfoVectorRoundTrip)
{
  const OcamModel m(bluefox());
  const OcamParams q = OcamModel::fromVector(m.toVector(), 752, 480, 185.0);
  EXPECT_EQ(q.pol, m.params().pol);
  EXPECT_EQ(q.invpol, m.params().invpol);
  EXPECT_EQ(q.xc, m.params().xc);
  EXPECT_EQ(q.e, m.params().e);
  EXPECT_THROW(OcamModel::fromVector({ 1, 2, 3 }, 752, 480, 185), std::invalid_argument);
}

TEST(OcamModel, RejectsBadParameters)
{
  OcamParams p = bluefox();
  p.pol[0] = 10;
  EXPECT_THROW(OcamModel{ p }, std::invalid_argument);
  p = bluefox();
  p.width = 0;
  EXPECT_THROW(OcamModel{ p }, std::invalid_argument);
  p = bluefox();
  p.c = 0;
  p.d = 0;
  EXPECT_THROW(OcamModel{ p }, std::invalid_argument);
  p = bluefox();
  p.pol = { -259.5, 0, 0.01, -0.0001 };  // turns back: not monotonic
  EXPECT_THROW(OcamModel{ p }, std::runtime_error);
}

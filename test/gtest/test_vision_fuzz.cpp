// The detector nodelet's message handling (DetectorCore) fed thousands of malformed images: wrong
// encodings, sizes that differ from CameraInfo, short buffers, all-zero and NaN depth, K = 0,
// missing transforms, out-of-order stamps.  No crash, and every rejection is counted.
#include <gtest/gtest.h>

#include <random>

#include <sensor_msgs/image_encodings.h>

#include "detector_core.h"
#include "render_test_util.h"

using namespace wall_building;
namespace enc = sensor_msgs::image_encodings;

namespace
{
sensor_msgs::CameraInfo info(int w, int h, double f)
{
  sensor_msgs::CameraInfo i;
  i.width = w;
  i.height = h;
  i.K = { f, 0, w / 2.0, 0, f, h / 2.0, 0, 0, 1 };
  return i;
}

sensor_msgs::Image image(const std::string& e, int w, int h, int bpp, double t)
{
  sensor_msgs::Image m;
  m.encoding = e;
  m.width = w;
  m.height = h;
  m.step = w * bpp;
  m.data.assign(size_t(m.step) * h, 0);
  m.header.stamp = ros::Time(t);
  m.header.frame_id = "uav1/rgbd";
  return m;
}
}  // namespace

TEST(Fuzz, MalformedImagesNeverCrash)
{
  DetectorCore core(render::OcamModel(render::test::bluefox()), vision::PipelineParams());
  vision::ModeRequest m;
  m.mode = vision::Mode::SCAN;
  core.setMode(m);
  Eigen::Isometry3d T = render::test::downCamera(Eigen::Vector3d(0, 0, 4.5));
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, 9), dim(0, 1000);
  const char* encodings[] = { "16UC1", "32FC1", "bgr8", "mono8", "rgb8", "8UC1", "", "16SC1" };
  double t = 100.0;
  int depth_fed = 0, colour_fed = 0;
  for (int i = 0; i < 3000; ++i)
  {
    const int kind = pick(rng);
    const bool depth = i % 2 == 0;
    std::string e = depth ? "16UC1" : "bgr8";
    int w = depth ? 848 : 752, h = 480, bpp = depth ? 2 : 3;
    sensor_msgs::CameraInfo ci = info(848, 480, 424);
    double stamp = (t += 0.05);
    const Eigen::Isometry3d* pose = &T;
    switch (kind)
    {
      case 0:
        e = encodings[dim(rng) % 8];
        break;
      case 1:
        w = dim(rng);
        h = dim(rng) % 600;
        break;
      case 2:
        ci.K[0] = 0;
        break;
      case 3:
        pose = nullptr;
        break;
      case 4:
        stamp -= 10.0;
        break;
      case 5:
        ci = info(dim(rng), dim(rng), dim(rng) % 2 ? NAN : 400);
        break;
      default:
        break;
    }
    sensor_msgs::Image img = image(e, w, h, bpp, stamp);
    if (kind == 6 && !img.data.empty())
      img.data.resize(img.data.size() / 2);  // short buffer
    if (kind == 7 && e == "16UC1")
      for (size_t k = 0; k + 1 < img.data.size(); k += 2)
        img.data[k] = uint8_t(dim(rng));  // random small depths
    if (kind == 8 && depth)
    {
      img = image("32FC1", 848, 480, 4, stamp);
      float* f = reinterpret_cast<float*>(img.data.data());
      for (size_t k = 0; k < img.data.size() / 4; ++k)
        f[k] = NAN;
    }
    if (kind == 9)
      img.step = 1;  // step shorter than a row
    if (depth)
    {
      vision::DepthResult r;
      EXPECT_NO_THROW(core.depth(img, ci, pose, 4.5, r));
      ++depth_fed;
    }
    else
    {
      vision::ColourResult r;
      EXPECT_NO_THROW(core.colour(img, pose, r));
      ++colour_fed;
    }
  }
  EXPECT_GE(depth_fed, 1000);
  EXPECT_GE(colour_fed, 1000);
  const auto& c = core.counts();
  for (int r = DetectorCore::ENCODING; r < DetectorCore::COUNT; ++r)
    EXPECT_GT(c[r], 0u) << DetectorCore::name(DetectorCore::Reject(r));
}

#include "detector_core.h"

#include <cmath>

#include <sensor_msgs/image_encodings.h>

namespace wall_building
{
const char* DetectorCore::name(Reject r)
{
  static const char* n[] = { "ok", "wrong encoding", "size mismatch", "bad camera_info", "no transform",
                             "out-of-order stamp", "no ground in depth" };
  return r < COUNT ? n[r] : "?";
}

DetectorCore::DetectorCore(const render::OcamModel& ocam, const vision::PipelineParams& p) : ocam_(ocam), params_(p)
{
}

void DetectorCore::setMode(const vision::ModeRequest& m)
{
  mode_ = m;
  if (pipe_)
    pipe_->setMode(m);
}

void DetectorCore::setParams(const vision::PipelineParams& p)
{
  params_ = p;
  if (pipe_)
    pipe_->setParams(p);
}

DetectorCore::Reject DetectorCore::depth(const sensor_msgs::Image& img, const sensor_msgs::CameraInfo& info,
                                         const Eigen::Isometry3d* T, double altimeter, vision::DepthResult& out,
                                         cv::Mat* debug)
{
  namespace enc = sensor_msgs::image_encodings;
  const bool u16 = img.encoding == enc::TYPE_16UC1 || img.encoding == enc::MONO16;
  if (!u16 && img.encoding != enc::TYPE_32FC1)
    return count(ENCODING);
  if (img.is_bigendian)
    return count(ENCODING);
  vision::DepthIntrinsics k;
  k.width = int(info.width);
  k.height = int(info.height);
  k.fx = info.K[0];
  k.fy = info.K[4];
  k.cx = info.K[2];
  k.cy = info.K[5];
  if (!k.valid() || k.width % 8 || k.height % 8 || k.width > 8192 || k.height > 8192)
    return count(CAMERA_INFO);
  const size_t bpp = u16 ? 2 : 4;
  if (img.width != info.width || img.height != info.height || img.step < img.width * bpp ||
      img.data.size() < size_t(img.step) * img.height)
    return count(SIZE);
  if (!T)
    return count(NO_TRANSFORM);
  const double t = img.header.stamp.toSec();
  if (t < last_depth_)
    return count(OUT_OF_ORDER);
  last_depth_ = t;
  if (!pipe_ || k.width != k_.width || k.height != k_.height || k.fx != k_.fx || k.fy != k_.fy || k.cx != k_.cx ||
      k.cy != k_.cy)
  {
    pipe_ = std::make_unique<vision::Pipeline>(k, ocam_, params_);
    pipe_->setMode(mode_);
    k_ = k;
  }
  // Wraps the message buffer: no copy.
  const cv::Mat m(int(img.height), int(img.width), u16 ? CV_16UC1 : CV_32FC1, const_cast<uint8_t*>(img.data.data()),
                  img.step);
  out = pipe_->processDepth(m, *T, t, altimeter, debug);
  return out.ground ? count(OK) : count(NO_DATA);
}

DetectorCore::Reject DetectorCore::colour(const sensor_msgs::Image& img, const Eigen::Isometry3d* T,
                                          vision::ColourResult& out, cv::Mat* debug)
{
  namespace enc = sensor_msgs::image_encodings;
  if (img.encoding != enc::BGR8)
    return count(ENCODING);
  if (int(img.width) != ocam_.params().width || int(img.height) != ocam_.params().height || img.step < img.width * 3 ||
      img.data.size() < size_t(img.step) * img.height)
    return count(SIZE);
  if (!T)
    return count(NO_TRANSFORM);
  const double t = img.header.stamp.toSec();
  if (t < last_colour_)
    return count(OUT_OF_ORDER);
  last_colour_ = t;
  if (!pipe_)  // colour before any depth image: the depth intrinsics are not needed for colour
  {
    vision::DepthIntrinsics k;
    k.width = 848;
    k.height = 480;
    k.fx = k.fy = 424;
    k.cx = 424;
    k.cy = 240;
    pipe_ = std::make_unique<vision::Pipeline>(k, ocam_, params_);
    pipe_->setMode(mode_);
    k_ = k;
  }
  const cv::Mat m(int(img.height), int(img.width), CV_8UC3, const_cast<uint8_t*>(img.data.data()), img.step);
  out = pipe_->processColour(m, *T, t, debug);
  return count(OK);
}

}  // namespace wall_building

/**
 * @file detector_core.h
 * @brief What the detector nodelet does with one message, without node handles (so a gtest can
 *        feed it malformed images): input validation with a counter per rejection reason, the
 *        pipeline (re)built from the depth CameraInfo, out-of-order stamps refused.
 */
#pragma once

#include <array>
#include <memory>
#include <string>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "wall_building/vision/pipeline.h"

namespace wall_building
{
class DetectorCore
{
public:
  enum Reject
  {
    OK = 0,
    ENCODING,      ///< not 16UC1/32FC1 (depth) or bgr8 (colour)
    SIZE,          ///< image size differs from CameraInfo / the OCam model, or the buffer is short
    CAMERA_INFO,   ///< K = 0, non-finite or unusable size
    NO_TRANSFORM,  ///< no transform at the image stamp
    OUT_OF_ORDER,  ///< stamp older than the last image of that camera
    NO_DATA,       ///< no ground in the depth image (all zero / NaN)
    COUNT
  };
  static const char* name(Reject r);

  DetectorCore(const render::OcamModel& ocam, const vision::PipelineParams& p);

  /// `T` = world_T_camera at the image stamp, nullptr when the lookup failed.
  Reject depth(const sensor_msgs::Image& img, const sensor_msgs::CameraInfo& info, const Eigen::Isometry3d* T,
               double altimeter, vision::DepthResult& out, cv::Mat* debug = nullptr);
  Reject colour(const sensor_msgs::Image& img, const Eigen::Isometry3d* T, vision::ColourResult& out,
                cv::Mat* debug = nullptr);

  void setMode(const vision::ModeRequest& m);
  void setParams(const vision::PipelineParams& p);
  const vision::ModeRequest& mode() const
  {
    return mode_;
  }
  const std::array<uint64_t, COUNT>& counts() const
  {
    return counts_;
  }

private:
  Reject count(Reject r)
  {
    ++counts_[r];
    return r;
  }
  render::OcamModel ocam_;
  vision::PipelineParams params_;
  vision::ModeRequest mode_;
  std::unique_ptr<vision::Pipeline> pipe_;
  vision::DepthIntrinsics k_;
  double last_depth_ = -1, last_colour_ = -1;
  std::array<uint64_t, COUNT> counts_{};
};

}  // namespace wall_building

/**
 * @file detector_params.h
 * @brief The detector nodelet's conversions: parameters (read once and validated; every missing or
 *        out-of-range one throws std::runtime_error naming it), dynamic_reconfigure, messages,
 *        the mode service request and diagnostics.
 */
#pragma once

#include <array>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/node_handle.h>

#include <wall_building/Detection.h>
#include <wall_building/DetectionConfig.h>
#include <wall_building/SetDetectorMode.h>

#include "detector_core.h"
#include "ros_params.h"

namespace wall_building
{
namespace detector_params
{
vision::PipelineParams load(const ros::NodeHandle& pnh);
render::OcamParams ocam(const ros::NodeHandle& pnh);
void toConfig(const vision::PipelineParams& p, DetectionConfig& c);
void fromConfig(const DetectionConfig& c, vision::PipelineParams& p);
wall_building::Detection toMsg(const vision::Detection& d, const std_msgs::Header& h);
bool modeFromRequest(const SetDetectorMode::Request& r, vision::ModeRequest& m, std::string& message);

/// Frames, accepted ones and processing time of one camera input.
struct Stats
{
  uint64_t frames = 0, ok = 0;
  double time = 0;  ///< [s] total
  void add(bool accepted, double dt)
  {
    ++frames;
    ok += accepted;
    time += dt;
  }
};
diagnostic_msgs::DiagnosticArray diagnostics(const std::string& name, const std::array<uint64_t, DetectorCore::COUNT>& counts,
                                             Stats stats[2], const vision::ModeRequest& mode);
}  // namespace detector_params
}  // namespace wall_building

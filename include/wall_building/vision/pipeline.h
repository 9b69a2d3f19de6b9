/**
 * @file pipeline.h
 * @brief The detectors of one UAV by mode (ROS-free): what the nodelet runs on each image.
 *
 * Modes (switched at run time): SCAN (walls from depth, bricks of every colour from colour),
 * GRASP (one colour: colour + depth bricks fused, the tracked brick), PLACE (channel layer, carried
 * brick type: the place spot), OFF.
 */
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "wall_building/render/ocam_model.h"
#include "wall_building/vision/brick_relative_pose.h"
#include "wall_building/vision/depth_detectors.h"
#include "wall_building/vision/fusion.h"
#include "wall_building/vision/place_detector.h"
#include "wall_building/vision/plate_detector.h"

namespace wall_building
{
namespace vision
{
enum class Mode : uint8_t
{
  OFF = 0,
  SCAN = 1,
  GRASP = 2,
  PLACE = 3,
};

struct ModeRequest
{
  Mode mode = Mode::OFF;
  uint8_t colour = TYPE_UNKNOWN;   ///< GRASP: the brick type to grasp
  int channel = 0;                 ///< PLACE: channel index (reported back)
  int layer = 1;                   ///< PLACE: 1 or 2
  uint8_t carried = TYPE_UNKNOWN;  ///< PLACE: the carried brick type
  bool has_heading = false;        ///< PLACE: `heading` is given
  double heading = 0;              ///< PLACE: [rad] mapped direction of the channel from its start end
};

struct PipelineParams
{
  GroundParams ground;
  WallParams wall;
  DepthBrickParams depth_brick;
  PlateParams plate;
  FusionParams fusion;
  PlaceParams place;
  double ground_z = 0.0;        ///< [m] world z of the arena ground for the colour camera
  double track_gate = 0.5;      ///< [m] the tracked brick may move this much between frames
  double roi_margin = 0.25;     ///< [m] GRASP colour search beyond the tracked brick's half length
  double depth_max_age = 0.2;   ///< [s] depth bricks (and the depth ground) older than this are not used
  /// GRASP: the colour camera's plate plane from the depth camera's ground (paper Sec. 5.2: "The
  /// LiDAR height measurement was not used during the grasping or placing of a brick. Instead, we
  /// used a ground plane distance estimated from the RealSense"), not from `ground_z` in the frame
  /// of the UAV's altitude estimate (whose drift, ~5 cm, moves a plate seen from 0.5 m by 1-3 cm).
  bool plate_ground_from_depth = true;
  double depth_ground_tolerance = 0.12;  ///< [m] a depth ground further than this from ground_z is not used
  /// [m] only while the depth camera is this close to the ground (its noise grows with the square
  /// of the range: the refined ground is ~4 cm off at 2 m, < 3 mm below 0.8 m)
  double depth_ground_max_height = 1.2;
};

struct DepthResult
{
  bool ground = false;
  GroundEstimate ground_estimate;
  std::vector<Detection> walls, bricks;
  PlaceResult place;
  bool place_valid = false;
};

struct ColourResult
{
  std::vector<Detection> bricks;  ///< fused with the latest depth bricks in GRASP
  int tracked = -1;               ///< GRASP: index in `bricks` of the tracked brick
  double tracked_heading = 0;     ///< eq. (6) heading of the tracked brick [rad]
  double plate_ground_z = NAN;    ///< [m] world z of the ground the plates were placed on
  bool ground_from_depth = false; ///< that ground is the depth camera's (else `ground_z`)
};

class Pipeline
{
public:
  Pipeline(const DepthIntrinsics& depth_k, const render::OcamModel& ocam, const PipelineParams& p);

  /// Thresholds changed at run time (dynamic_reconfigure).
  void setParams(const PipelineParams& p);
  void setMode(const ModeRequest& m);
  const ModeRequest& mode() const
  {
    return mode_;
  }

  /// One depth image (CV_16UC1 [mm] or CV_32FC1 [m], the intrinsics' size) at time t [s].
  DepthResult processDepth(const cv::Mat& depth, const Eigen::Isometry3d& world_T_cam, double t,
                           double altimeter = NAN, cv::Mat* debug = nullptr);
  /// One colour image (CV_8UC3 BGR, the OCam size) at time t [s].
  ColourResult processColour(const cv::Mat& bgr, const Eigen::Isometry3d& world_T_cam, double t, cv::Mat* debug = nullptr);

  const DepthIntrinsics& depthIntrinsics() const
  {
    return depth_k_;
  }
  const render::OcamModel& ocam() const
  {
    return plates_.model();
  }

private:
  DepthIntrinsics depth_k_;
  ReducedGeometry geo_;
  PlateDetector plates_;
  PipelineParams p_;
  ModeRequest mode_;
  PlaceMask mask_;
  PlaceContext place_ctx_;
  BrickRelativePose tracker_;
  DepthFrame frame_;
  std::vector<Detection> last_depth_bricks_;
  double last_depth_t_ = -1e9;
  double last_ground_z_ = NAN;      ///< world z of the ground in the latest depth frame
  double last_ground_t_ = -1e9;
};

}  // namespace vision
}  // namespace wall_building

#include "wall_building/vision/pipeline.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace wall_building
{
namespace vision
{
Pipeline::Pipeline(const DepthIntrinsics& k, const render::OcamModel& ocam, const PipelineParams& p)
  : depth_k_(k), geo_(k, 8), plates_(ocam, p.plate), p_(p)
{
}

void Pipeline::setParams(const PipelineParams& p)
{
  p_ = p;
  plates_.setParams(p.plate);
}

void Pipeline::setMode(const ModeRequest& m)
{
  const bool changed = m.mode != mode_.mode || m.colour != mode_.colour || m.carried != mode_.carried;
  // A new place request (another channel, layer or direction): the heading continuity restarts.
  if (changed || m.channel != mode_.channel || m.layer != mode_.layer || m.has_heading != mode_.has_heading ||
      m.heading != mode_.heading)
  {
    place_ctx_ = PlaceContext();
    place_ctx_.has_heading = m.has_heading && std::isfinite(m.heading);
    place_ctx_.heading = place_ctx_.has_heading ? m.heading : 0.0;
  }
  // The carried brick's mask is made once per carry: when PLACE begins.  A later PLACE request of
  // the same carry (another carried length, e.g. the release check) keeps it: rebuilt there, it
  // would take the placed brick below for the carried one.
  if (m.mode != mode_.mode)
    mask_.reset();
  mode_ = m;
  if (changed)
  {
    tracker_.reset();
    last_depth_bricks_.clear();
    last_ground_t_ = -1e9;
  }
}

DepthResult Pipeline::processDepth(const cv::Mat& depth, const Eigen::Isometry3d& T, double t, double altimeter,
                                   cv::Mat* debug)
{
  DepthResult r;
  if (mode_.mode == Mode::OFF)
    return r;
  if (mode_.mode == Mode::PLACE)
  {
    // The automatic mask: what is near the camera right after the grasp (brick, leg); a pixel is
    // dropped only while it still sees it.
    reduceMinValid(depth, geo_.block(), frame_.reduced);
    mask_.update(frame_.reduced, p_.place.mask_range, p_.place.mask_frames);
    mask_.apply(frame_.reduced, p_.place.mask_tolerance);
    r.ground = prepareReduced(geo_, p_.ground, T, altimeter, frame_);
  }
  else
    r.ground = prepareDepth(geo_, p_.ground, depth, T, altimeter, nullptr, frame_);
  r.ground_estimate = frame_.ground;
  if (!r.ground)
    return r;
  if (mode_.mode == Mode::GRASP && p_.plate_ground_from_depth &&
      frame_.ground.camera_height <= p_.depth_ground_max_height)
  {
    last_ground_z_ = fineGroundZ(depth, depth_k_, T, frame_.ground.ground_z);
    last_ground_t_ = std::isfinite(last_ground_z_) ? t : -1e9;
  }
  cv::Mat bin;
  cv::Mat* bin_out = debug ? &bin : nullptr;
  switch (mode_.mode)
  {
    case Mode::SCAN:
      detectWalls(geo_, frame_, p_.wall, r.walls, bin_out);
      break;
    case Mode::GRASP:
      detectDepthBricks(geo_, frame_, p_.depth_brick, mode_.colour, r.bricks, bin_out);
      last_depth_bricks_ = r.bricks;
      last_depth_t_ = t;
      break;
    case Mode::PLACE:
      place_ctx_.t = t;
      r.place = detectPlace(geo_, frame_, p_.place, mode_.layer, brickLength(mode_.carried), bin_out, &place_ctx_);
      rememberSeen(place_ctx_.seen, r.place.observed, t, p_.place.memory, p_.place.bin);
      r.place_valid = r.place.spot;
      if (r.place.wall)
      {
        place_ctx_.has_previous = true;
        place_ctx_.previous = r.place.heading;
      }
      if (r.place.row_end_seen)
      {
        place_ctx_.has_row_end = true;
        place_ctx_.row_end = r.place.row_end;
      }
      break;
    default:
      break;
  }
  if (debug && !bin.empty())
    cv::resize(bin, *debug, cv::Size(), geo_.block(), geo_.block(), cv::INTER_NEAREST);
  return r;
}

ColourResult Pipeline::processColour(const cv::Mat& bgr, const Eigen::Isometry3d& T, double t, cv::Mat* debug)
{
  ColourResult r;
  if (mode_.mode != Mode::SCAN && mode_.mode != Mode::GRASP)
    return r;
  const uint8_t wanted = mode_.mode == Mode::GRASP ? mode_.colour : uint8_t(TYPE_UNKNOWN);
  std::vector<Detection> colour;
  // Grasping a tracked brick: only the image around it (roi_margin beyond its plate's reach).
  cv::Rect roi;
  const bool use_roi = mode_.mode == Mode::GRASP && tracker_.tracking() &&
                       plates_.regionOf(T, tracker_.brick() + Eigen::Vector3d(0, 0, 0.5 * BRICK_HEIGHT + p_.plate.plate_height - BRICK_HEIGHT),
                                        0.5 * brickLength(wanted) + p_.roi_margin, roi);
  r.plate_ground_z = p_.ground_z;
  if (mode_.mode == Mode::GRASP && p_.plate_ground_from_depth && std::abs(t - last_ground_t_) <= p_.depth_max_age &&
      std::abs(last_ground_z_ - p_.ground_z) <= p_.depth_ground_tolerance)
  {
    r.plate_ground_z = last_ground_z_;
    r.ground_from_depth = true;
  }
  plates_.detect(bgr, T, r.plate_ground_z, wanted, colour, nullptr, use_roi ? &roi : nullptr);
  if (debug)
    *debug = plates_.mask();
  if (mode_.mode == Mode::SCAN)
  {
    r.bricks = std::move(colour);
    return r;
  }
  const bool fresh = std::abs(t - last_depth_t_) <= p_.depth_max_age;
  r.bricks = fuseBricks(colour, fresh ? last_depth_bricks_ : std::vector<Detection>(), p_.fusion);
  r.tracked = tracker_.track(r.bricks, wanted, T.translation().head<2>(), p_.track_gate);
  if (r.tracked >= 0)
    r.tracked_heading = tracker_.selectHeading(r.bricks[r.tracked].heading);
  return r;
}

}  // namespace vision
}  // namespace wall_building

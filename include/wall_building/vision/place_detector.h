/**
 * @file place_detector.h
 * @brief Place detection (paper Sec. 7.1, Fig. 17-18): an automatically created mask removes the
 *        carried brick and the UAV leg, the wall is thresholded, closed against the tiled top and
 *        eroded to remove the acrylic wings; the place is the leftmost free spot of the active
 *        layer at the carried brick's length, measured from the leftmost border of the wall
 *        region (beyond the paper, by default: the free spot after the last brick run in view,
 *        PlaceParams::after_last_run).
 *
 * Beyond the paper (docs/detectors.md "Place detection"): the channel is the strip of the wall
 * width holding the most wall pixels (near the mapped channel direction when it is given), so a
 * neighbour meeting it at the W joint is not part of it; its start end is where the channel's
 * full cross-section begins; every pixel is put on the plane of its own surface level (channel
 * floor, layer-1 top, ...); unobserved stretches (masked, invalid, out of view) are never free.
 *
 * Heading convention of the result: the channel axis pointing away from the channel's start end
 * (the end the spot is measured from, "left" in Sec. 7.1): along the mapped channel direction
 * when the request gives it; otherwise toward the image's right (toward the image's top when the
 * axis lies within 45 deg of the image's vertical) on the first detection of a request and, after
 * that, the orientation nearest to the previous detection's (it never flips between frames).
 */
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "wall_building/vision/depth_detectors.h"

namespace wall_building
{
namespace vision
{
struct PlaceParams
{
  double above_ground = 1.0;  ///< [m] wall threshold (as Sec. 5.2)
  int close_px = 5;           ///< [px] closing against the tiled top
  int erode_px = 3;           ///< [px] erosion removing the wings
  double wall_height = 1.7;   ///< [m] channel floor above ground (layer 1 base)
  /// [m/m] the 8 x 8 minimum lifts a surface by about this per metre of range (the stereo noise
  /// spreads more with range): the ground, wall_height farther than the wall's top, more than the
  /// top, so the expected floor is wall_height x (1 - this) above the ground estimate
  double range_bias = 0.05;
  double layer_height = 0.2;  ///< [m] brick height (layer 2 base = wall_height + this)
  double occupied_margin = 0.1;  ///< [m] surface this far above the layer base is a brick
  double end_gap = 0.05;      ///< [m] gap left at the channel end and between bricks (arena slots)
  double bin = 0.05;          ///< [m] along-channel bins
  double wall_width = 0.30;   ///< [m] width of the wall block top (arena constants)
  double floor_width = 0.24;  ///< [m] width of the channel floor (arena constants)
  double brick_width = 0.20;  ///< [m] width of a brick's top: the cross-section over a brick row
  double search_angle = 0.35; ///< [rad] axis search around the previous frame's direction
  double mapped_search_angle = 0.005;  ///< [rad] ... around the mapped direction given by the request
  int min_bin_px = 2;         ///< [px] central pixels a bin needs to be observed (free or occupied)
  int min_brick_bins = 3;     ///< occupied bins in a row that make a brick (shorter runs: noise)
  /// [m] a wall pixel is a surface of its level only within this of the level's plane (between
  /// two levels it sees a face: the row's end face would be projected beyond the row's end)
  double level_tolerance = 0.05;
  double mask_range = 0.8;    ///< [m] automatic mask: depth nearer than this right after a grasp
  int mask_frames = 5;        ///< frames accumulated into the mask
  double mask_tolerance = 0.1;  ///< [m] a masked pixel is dropped while its depth is within this beyond
                                ///< the attached object's (it still sees the brick or leg)
  /// true: a stretch not seen (masked, invalid) hides the channel's start end and ends a free
  /// stretch; false: only the image border hides the start and unseen bins count as free (the
  /// paper's fixed mask), unless the memory saw a brick there.  true is right in principle but,
  /// with the mission's placing geometry (the spot and its neighbour under the body), leaves no
  /// complete spot (docs/detectors.md "Unseen stretches").
  bool strict_unseen = false;
  double memory = 4.0;  ///< [s] a stretch unseen now (under a leg, the carried brick) takes the state an
                        ///< earlier frame of the request saw there, at most this old
  /// [m] a free stretch after the row's end that runs to the image border (the wall continues
  /// beyond the view) and is at least this long gives the spot even when shorter than the carried
  /// brick: the channel is filled from its start, so the wall after the row's end is free (a
  /// GREEN or BLUE spot never fits the D435's view along the channel); 0 = off
  double open_end = 0.25;
  /// true: the spot is after the last brick run in view (a free stretch before it, e.g. the gap
  /// an abandoned slot leaves, is passed); false: the paper's leftmost free spot.  The mission
  /// fills a row from its start and skips abandoned slots (docs/detectors.md "After the last run").
  bool after_last_run = true;
};

/// One along-channel bin a frame saw free or occupied (the detector's memory of the request).
struct SeenBin
{
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< [m] world: the bin's centre on the channel axis
  bool occupied = false;
  double t = 0;  ///< [s] the frame's time
};

struct PlaceResult
{
  bool wall = false;              ///< a wall region was found
  bool left_end_visible = false;  ///< false: move left to see the channel's end
  bool spot = false;              ///< a free spot was found
  /// The spot's left neighbour is in view: the channel's start end or, beyond the paper, the end of
  /// the brick row before the spot seen in this frame (the place "next to the rightmost brick",
  /// Sec. 8.3), so a far slot is confirmed without the channel's start in view.
  bool complete = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] world: centre of the brick's bottom at the spot
  Eigen::Vector3d left_end = Eigen::Vector3d::Zero();  ///< [m] leftmost wall point
  double heading = 0;             ///< [rad] channel axis pointing away from its start end (see above)
  bool open_ended = false;        ///< the spot runs beyond the view (PlaceParams::open_end)
  bool row_end_seen = false;      ///< the end of the bricks before the spot was seen in this frame
  Eigen::Vector2d row_end = Eigen::Vector2d::Zero();  ///< [m] world: that end (on the channel axis)
  std::vector<SeenBin> observed;  ///< the bins this frame saw free or occupied (for the memory)
};

/// What the detector knows besides the image: the mapped channel direction, the last frame's axis.
struct PlaceContext
{
  bool has_heading = false;  ///< the request gave the mapped channel's direction
  double heading = 0;        ///< [rad] direction of the channel from its start end
  bool has_previous = false; ///< a previous frame of this request found the channel
  double previous = 0;       ///< [rad] its heading
  bool has_row_end = false;  ///< an earlier frame saw where the layer's bricks end
  Eigen::Vector2d row_end = Eigen::Vector2d::Zero();  ///< [m] world: there (hidden later, e.g. by the carried brick)
  double t = 0;                ///< [s] time of the frame being processed
  std::vector<SeenBin> seen;   ///< what earlier frames of the request saw (rememberSeen)
};

/// Merges a frame's observed bins into the memory: the newest state per place (bins closer than
/// `bin` / 2 replace each other), entries older than `max_age` [s] before `t` dropped.
void rememberSeen(std::vector<SeenBin>& seen, const std::vector<SeenBin>& observed, double t, double max_age,
                  double bin);

/// The automatic mask of the carried brick and legs (Sec. 7.1), at reduced resolution.  It keeps,
/// per pixel, the depth of what was nearer than the mask range in the first frames of the carry
/// (over the pixel and its 8 neighbours: the edge may sway by a pixel); a pixel is dropped only
/// while it still sees that object (its depth invalid or within the tolerance beyond it).  So the
/// brick let go uncovers its pixels at once: the placed brick below is seen (the release check),
/// the rigid legs stay masked.
class PlaceMask
{
public:
  void reset()
  {
    frames_ = 0;
    near_.release();
  }
  /// Adds the near pixels of `reduced` [m] while fewer than `frames` frames were seen.
  void update(const cv::Mat& reduced, double range, int frames);
  /// Drops (sets 0) the pixels of `reduced` that still see the attached object.
  void apply(cv::Mat& reduced, double tolerance) const;
  /// CV_32FC1 [m]: depth of the attached object per pixel, 0 = none.
  const cv::Mat& nearDepth() const
  {
    return near_;
  }
  bool ready(int frames) const
  {
    return frames_ >= frames;
  }

private:
  cv::Mat near_;
  int frames_ = 0;
};

/// Leftmost free spot of `layer` (1, 2) for a brick of `length` [m] on the wall in frame `f`.
/// `ctx` (optional): the mapped direction and the previous heading (continuity).
PlaceResult detectPlace(const ReducedGeometry& geo, const DepthFrame& f, const PlaceParams& p, int layer, double length,
                        cv::Mat* binary = nullptr, const PlaceContext* ctx = nullptr);

/// A point of the channel strip in its frame: s along the axis, l across it [m].
struct StripPoint
{
  double s = 0, l = 0;
  int level = 0;       ///< surface level: 0 channel floor, 1 layer-1 top, ...
  bool edge = false;   ///< next to the image border or to invalid/masked depth
  bool cut = false;    ///< next to the image border or to masked/invalid depth whatever strict_unseen says
};

/// [m] the channel floor's altitude (level 0) from the altitudes `zs` of the wall's pixels within
/// [lo, hi]: the floor and the layers' tops lie on a comb of period `period` (the brick height); its
/// phase is the one holding most altitudes within +-`tooth` [m] of a tooth; the lowest tooth holding
/// at least a quarter of the fullest one's is the floor or a layer's top, `expected` [m] (the floor
/// expected from the ground estimate) tells which level (0..`max_level`); refined to the median of
/// that tooth's altitudes.  NaN when no altitude lies in the range.
double floorLevel(const std::vector<float>& zs, double lo, double hi, double period, double expected, int max_level,
                  double tooth = 0.03);

/// The straight strip of width `width` [m] holding most of `xy`: axis angle (mod pi) searched in
/// [centre - half_range, centre + half_range] by `step` [rad], refined on the strip's mid-line.
/// Returns false when fewer than 5 points.  `offset`: lateral position of the strip's centre.
/// `unseen_next` (optional, per point): next to unseen depth, so not an edge of the wall.
/// `edge_inset` [m] (>= 0 to use it): how far the points' outermost lie inside the wall's edges (the
/// erosion): the mid-line is fitted on the bins showing both edges and also on those showing one
/// edge with the other next to unseen depth, at `width` / 2 - `edge_inset` from the seen one.
/// `levels` (optional, per point: 0 the channel floor / block top, 1 a layer-1 top, ...) with
/// `top_width` [m] > 0: a bin holding a brick top (level >= 1) is measured on its highest level's
/// points alone, at `top_width` (the bricks lie centred in the channel).
bool findStrip(const std::vector<Eigen::Vector2d>& xy, double width, double centre, double half_range, double step,
               double& axis, double& offset, const std::vector<uint8_t>* unseen_next = nullptr,
               double edge_inset = -1.0, const std::vector<int>* levels = nullptr, double top_width = -1.0);

}  // namespace vision
}  // namespace wall_building

#include "wall_building/vision/place_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace wall_building
{
namespace vision
{
namespace
{
/// Per along-channel bin: what the strip's pixels say.
struct Bin
{
  int left = 0, right = 0;  ///< wall pixels in the two outer thirds of the cross-section
  int centre = 0;           ///< wall pixels in the middle third
  int free_left = 0, free_right = 0, free = 0;  ///< rays through the strip (its thirds) that reached the ground
  int crossing = 0;         ///< wall pixels beside the strip: another wall crosses it here
  /// Part of the channel: wall seen, and each outer third either wall or unseen (masked, invalid);
  /// a third seen free (a neighbour at the W joint covers only the other one) is not, nor a bin
  /// crossed by another wall (the neighbour) unless the whole cross-section is seen.
  bool wall() const
  {
    return left + right + centre > 0 && (left > 0 || free_left == 0) && (right > 0 || free_right == 0) &&
           (crossing == 0 || (left > 0 && right > 0));
  }
  std::vector<int> levels;  ///< surface levels of the central pixels (channel floor width)
  /// Largest s of a central pixel on the requested layer or above, per lateral lane (Bin::lanes across the channel floor): the row's end
  /// is the lanes' median, not the one farthest pixel (the stereo noise lifts single pixels
  /// beyond the end face to the layer above).
  std::array<double, 6> lane_s{ { -INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY, -INFINITY } };
  double rowEnd() const
  {
    std::array<double, 6> v;
    int n = 0;
    for (double x : lane_s)
      if (std::isfinite(x))
        v[n++] = x;
    if (n == 0)
      return -INFINITY;
    std::sort(v.begin(), v.begin() + n);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
};

/// The highest level a top can have in view (layer 2 bricks' tops).
constexpr int kMaxTopLevel = 2;

enum class Occ
{
  UNKNOWN,
  FREE,
  OCCUPIED
};
}  // namespace

PlaceResult detectPlace(const ReducedGeometry& geo, const DepthFrame& f, const PlaceParams& p, int layer, double length,
                        cv::Mat* binary, const PlaceContext* ctx)
{
  PlaceResult res;
  if (!f.ground.valid || !(length > 0) || layer < 1)
    return res;
  const int W = f.z.cols, H = f.z.rows;
  const float thr = float(f.ground.ground_z + p.above_ground);
  cv::Mat bin = f.z > thr;  // NaN compares false
  cv::morphologyEx(bin, bin, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.close_px, p.close_px)));
  cv::erode(bin, bin, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.erode_px, p.erode_px)));
  // Invalid or masked depth (NaN).  Not `f.z != f.z`: OpenCV compares a matrix with itself as
  // all equal, NaN included (the unseen stretches were never found).
  cv::Mat nan_mask(H, W, CV_8UC1);
  for (int y = 0; y < H; ++y)
  {
    const float* z = f.z.ptr<float>(y);
    uint8_t* m = nan_mask.ptr<uint8_t>(y);
    for (int x = 0; x < W; ++x)
      m[x] = std::isnan(z[x]) ? 255 : 0;
  }
  bin &= ~nan_mask;  // the closing must not invent wall where the depth is invalid or masked
  // The surface levels from the wall itself: the ground estimate carries the bias of the 8 x 8
  // minimum at the ground's range, the wall is nearer.  The wall's tops are level: its altitudes
  // peak there, while its side faces, seen beside the wall by the offset camera and above the
  // threshold, spread over a metre below the floor.  The lowest clear peak is the channel floor or
  // a layer's top (layer 1 full in view): the expected height tells which.  The peaks are the teeth
  // of a comb of period layer_height (floorLevel): the wings' tops, half-way between two levels, and
  // the floor's lips beside a full layer 1 made a peak of their own, 0.07-0.16 m above the floor,
  // taken for the floor in half the layer-2 views (full trial seed 2, session 14: the channel's
  // floor 1.65-1.86 m for 1.70, the layer-1 tops dropped as between levels).  (The lower 20 % quantile
  // of the altitudes, used before, fell on the side face when bricks covered most of the floor in
  // view: full ROS trial seed 3, uav3's release check 1.5 m over channel 2, the floor 0.18 m too
  // low, the whole wall "occupied", no spot: a bounced GREEN taken as placed.)
  std::vector<float> zs;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (bin.at<uint8_t>(y, x))
        zs.push_back(f.z.at<float>(y, x));
  if (zs.size() < 5)
    return res;
  // (the ground lies wall_height farther than the wall's top: the 8 x 8 minimum lifts it more)
  const double floor_expected = f.ground.ground_z + p.wall_height * (1.0 - p.range_bias);
  // (searched from the wall threshold up: the ground estimate, from the image's farthest pixels,
  // was 0.25 m high over a wall whose bricks filled the view, gtest NoSpotBeforeARowThatRunsBeyondTheView)
  const double floor0 = floorLevel(zs, thr, floor_expected + (kMaxTopLevel + 0.5) * p.layer_height + 0.3,
                                   p.layer_height, floor_expected, kMaxTopLevel);  // channel floor (level 0)
  if (!std::isfinite(floor0))
    return res;
  const double base_z = floor0 + p.layer_height * (layer - 1);
  // The erosion again, on the tops alone: a wall's side face, seen from a camera beside it, is
  // above the threshold and shielded the top's near edge from the first erosion while the far
  // edge lost its outermost pixel, shifting the channel's mid-line toward the camera by half a
  // reduced pixel (docs/detectors.md "The channel's mid-line").  Both edges lose one now.
  {
    cv::Mat closed = f.z > thr;
    cv::morphologyEx(closed, closed, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.close_px, p.close_px)));
    // (invalid or masked depth neither erodes a top nor becomes one, as in the first erosion)
    cv::Mat tops = ((f.z >= float(floor0 - 0.5 * p.layer_height)) & closed) | nan_mask;
    cv::erode(tops, bin, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.erode_px, p.erode_px)));
    bin &= ~nan_mask;
  }
  if (binary)
    bin.copyTo(*binary);
  // Wall pixels on the plane of their own surface level; rays that reached the ground, on the
  // channel floor's plane (nothing stands there at the wall's height).
  std::vector<Eigen::Vector2d> wall_xy, free_xy;
  std::vector<int> wall_level;
  std::vector<uint8_t> wall_edge, wall_cut;
  // Unseen: invalid or masked depth, grown by what the erosion removed next to it (+1 px).
  // (strict_unseen: see PlaceParams; otherwise only the image border hides the start end)
  cv::Mat unseen = p.strict_unseen ? nan_mask.clone() : cv::Mat(H, W, CV_8UC1, cv::Scalar(0));
  cv::dilate(unseen, unseen, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.erode_px + 2, p.erode_px + 2)));
  // The image border counts as unseen as deep as the morphology reaches (the erosion removes the
  // wall's outermost pixels there: a wall cut by the border must still touch "unseen").
  const int m = p.erode_px / 2 + 1;
  const auto invalid = [&](int x, int y) {
    return x < m || y < m || x >= W - m || y >= H - m || unseen.at<uint8_t>(y, x);
  };
  // For the channel's cross-section: an edge beside masked or invalid depth (the carried brick's
  // shadow) may be cut whatever strict_unseen says (a cut edge would pull the mid-line aside).
  cv::Mat hidden_px;
  cv::dilate(nan_mask, hidden_px, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.erode_px + 2, p.erode_px + 2)));
  const auto hidden = [&](int x, int y) {
    return x < m || y < m || x >= W - m || y >= H - m || hidden_px.at<uint8_t>(y, x);
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
    {
      const float z = f.z.at<float>(y, x);
      if (std::isnan(z))
        continue;
      Eigen::Vector2d xy;
      if (bin.at<uint8_t>(y, x))
      {
        // Tops on their level's plane; side faces (below the channel floor's level, seen beside
        // the wall from an offset camera) say nothing about the top and are left out.
        if (z < floor0 - 0.5 * p.layer_height)
          continue;
        const int lev = std::min(4, int(std::lround((z - floor0) / p.layer_height)));
        // Between two levels: a face (the end face of a brick row, seen from the camera ahead of
        // it, projected onto the level above would lie beyond the row's end), not a top.
        if (std::abs(z - floor0 - lev * p.layer_height) > p.level_tolerance)
          continue;
        if (!geo.onPlane(x, y, f.world_T_cam, floor0 + lev * p.layer_height, xy))
          continue;
        wall_xy.push_back(xy);
        wall_level.push_back(lev);
        // At the image border or beside removed/invalid pixels the wall may continue unseen.
        wall_edge.push_back(invalid(x - 1, y) || invalid(x + 1, y) || invalid(x, y - 1) || invalid(x, y + 1));
        wall_cut.push_back(hidden(x - 1, y) || hidden(x + 1, y) || hidden(x, y - 1) || hidden(x, y + 1));
      }
      else if (z <= thr && geo.onPlane(x, y, f.world_T_cam, floor0, xy))
        free_xy.push_back(xy);
    }
  if (wall_xy.size() < 5)
    return res;
  // The channel: the strip of the wall's width with the most wall pixels, near the mapped or the
  // previous direction when known (the W's neighbours meet it at 90 +- 15 deg).
  const bool narrow = ctx && (ctx->has_heading || ctx->has_previous);
  const double centre = !ctx ? 0.5 * M_PI : ctx->has_heading ? ctx->heading : ctx->has_previous ? ctx->previous : 0.5 * M_PI;
  double axis = 0, offset = 0;
  const double range = !narrow ? 0.5 * M_PI : ctx->has_heading ? p.mapped_search_angle : p.search_angle;
  // Footprint of one reduced pixel at the channel [m]; the erosion takes (erode_px - 1) / 2 of them
  // off each edge of the top.
  const double pix = std::max(0.1, f.world_T_cam.translation().z() - floor0) * (geo.ray(1, 0) - geo.ray(0, 0)).x();
  if (!findStrip(wall_xy, p.wall_width, centre, range, narrow ? std::min(0.01, range / 5) : 0.02, axis,
                 offset, &wall_cut, 0.5 * (p.erode_px - 1) * pix, &wall_level, p.brick_width))
    return res;
  Eigen::Vector2d u(std::cos(axis), std::sin(axis)), n(-u.y(), u.x());
  // Orientation (place_detector.h): away from the channel's start end.
  Eigen::Vector2d ref;
  if (ctx && ctx->has_heading)
    ref = Eigen::Vector2d(std::cos(ctx->heading), std::sin(ctx->heading));
  else if (ctx && ctx->has_previous)
    ref = Eigen::Vector2d(std::cos(ctx->previous), std::sin(ctx->previous));
  else
  {
    const Eigen::Vector2d cx = f.world_T_cam.linear().col(0).head<2>(), cy = f.world_T_cam.linear().col(1).head<2>();
    ref = std::abs(u.dot(cx)) >= std::abs(u.dot(cy)) ? cx : Eigen::Vector2d(-cy);
  }
  if (u.dot(ref) < 0)
  {
    u = -u;
    n = -n;
    offset = -offset;
  }
  res.wall = true;
  res.heading = std::atan2(u.y(), u.x());
  // The strip's pixels in its frame.
  const double half = 0.5 * p.wall_width, third = p.wall_width / 6.0, centre_half = 0.5 * p.floor_width - 0.02;
  const double free_half = half - 0.03;  // rays to the ground this close to the axis were inside the strip
  std::vector<StripPoint> pts;
  std::vector<double> beside;  // s of wall pixels beside the strip
  double s_lo = INFINITY, s_hi = -INFINITY;
  for (size_t i = 0; i < wall_xy.size(); ++i)
  {
    StripPoint q;
    q.l = n.dot(wall_xy[i]) - offset;
    if (std::abs(q.l) > half + 0.04)
    {
      if (std::abs(q.l) > half + 0.06 && std::abs(q.l) < half + 0.4)
        beside.push_back(u.dot(wall_xy[i]));
      continue;
    }
    q.s = u.dot(wall_xy[i]);
    q.level = wall_level[i];
    q.edge = wall_edge[i];
    q.cut = wall_cut[i];
    s_lo = std::min(s_lo, q.s);
    s_hi = std::max(s_hi, q.s);
    pts.push_back(q);
  }
  if (pts.size() < 5)
    return PlaceResult();  // (not `res`, whose wall flag is set: left_end = 0, the world origin)
  const int nb = int((s_hi - s_lo) / p.bin) + 1;
  const auto binOf = [&](double s) { return int(std::floor((s - s_lo) / p.bin)); };
  std::vector<Bin> bins(nb);
  for (const StripPoint& q : pts)
  {
    Bin& b = bins[std::min(nb - 1, binOf(q.s))];
    if (q.l < -third)
      ++b.left;
    else if (q.l > third)
      ++b.right;
    else
      ++b.centre;
    if (std::abs(q.l) <= centre_half)
    {
      b.levels.push_back(q.level);
      if (q.level >= layer)
      {
        const int lane = std::clamp(int((q.l + centre_half) / (2 * centre_half) * 6), 0, 5);
        b.lane_s[lane] = std::max(b.lane_s[lane], q.s);
      }
    }
  }
  for (double sb : beside)
  {
    const int b = binOf(sb);
    if (b >= 0 && b < nb)
      ++bins[b].crossing;
  }
  for (const Eigen::Vector2d& xy : free_xy)
  {
    const double l = n.dot(xy) - offset;
    if (std::abs(l) > free_half)
      continue;
    const int b = binOf(u.dot(xy));
    if (b < 0 || b >= nb)
      continue;
    ++bins[b].free;
    if (l < -third)
      ++bins[b].free_left;
    else if (l > third)
      ++bins[b].free_right;
  }
  // The channel run: bins of the channel (Bin::wall); gaps without any ray reaching the ground
  // (masked, invalid) do not end it.  The longest run is the channel.
  int best_first = -1, best_last = -1, best_full = 0;
  for (int b = 0; b < nb;)
  {
    if (!bins[b].wall())
    {
      ++b;
      continue;
    }
    int last = b, full = 0, e = b;
    for (; e < nb; ++e)
    {
      if (bins[e].wall())
      {
        last = e;
        full += bins[e].crossing == 0;  // (a crossing wall's bins do not make the run a channel)
      }
      else if (bins[e].free > 0)
        break;
    }
    if (full > best_full)
    {
      best_full = full;
      best_first = b;
      best_last = last;
    }
    b = e;
  }
  // A strip laid across another wall (the W neighbour, 90 deg to the request's direction) holds
  // its cross-section with the wall beside the strip in every bin, and the neighbour's end at the
  // joint is a square of the wall's width: no channel is shorter than twice its width in view.
  // (No run: no channel either.  The nodelet published such a result at left_end = 0, the world
  // origin: the mission counted them "too far from the plan", full ROS trial seed 32.)
  if (best_first < 0 || best_full * p.bin < 2.0 * p.wall_width - 1e-9)
    return PlaceResult();
  // The start end: where the outer thirds seen in the run's first bin begin (a neighbour at the
  // W joint covers one of them before the channel starts, the larger start is the channel's),
  // grown back by what the erosion removed.
  const double from = s_lo + (best_first - 1) * p.bin, to = s_lo + (best_first + 1) * p.bin;
  double start_left = INFINITY, start_right = INFINITY, start_any = INFINITY;
  for (const StripPoint& q : pts)
    if (q.s >= from && q.s < to)
    {
      if (q.l < -third)
        start_left = std::min(start_left, q.s);
      else if (q.l > third)
        start_right = std::min(start_right, q.s);
      if (q.s >= from + p.bin)
        start_any = std::min(start_any, q.s);
    }
  const Bin& first = bins[best_first];
  double wall_start = start_any;
  if (first.left && first.right)
    wall_start = std::max(start_left, start_right);
  else if (first.left)
    wall_start = start_left;
  else if (first.right)
    wall_start = start_right;
  // At a W joint the neighbour crosses the strip's start: the channels' centre lines meet there
  // (docs/arena_format.md), so the start is the middle of the neighbour's top across the strip.
  int cross_lo = -1, cross_hi = -1;
  for (int b = std::max(0, best_first - 2); b <= std::min(nb - 1, best_first + 3) && cross_lo < 0; ++b)
    if (bins[b].crossing > 0)
    {
      cross_lo = cross_hi = b;
      while (cross_lo > 0 && bins[cross_lo - 1].crossing > 0)
        --cross_lo;
      while (cross_hi + 1 < nb && bins[cross_hi + 1].crossing > 0)
        ++cross_hi;
    }
  // (Only when the run's first bin lacks an outer third; otherwise both thirds give it directly.)
  if (first.left && first.right)
    cross_lo = -1;
  if (cross_lo >= 0)
  {
    std::vector<double> c;
    for (double sb : beside)
      if (sb >= s_lo + cross_lo * p.bin && sb < s_lo + (cross_hi + 1) * p.bin)
        c.push_back(sb);
    if (c.size() >= 3)
    {
      std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
      wall_start = c[c.size() / 2];
    }
  }
  const double s0 = wall_start - (cross_lo >= 0 ? 0.0 : 0.5 * (p.erode_px - 1) * pix);
  // Next to masked depth too, whatever strict_unseen says, unless the floor is seen just before the
  // start within the strip (rays reaching the ground there) or the W neighbour crosses there: the
  // wall under the carried brick's shadow may run on toward the start (seen from 0.28 m beside the
  // channel the shadow covered its first 0.68 m and the spot was taken as complete there, full
  // trial seed 4, session 13).
  bool edge = false, cut = false;
  for (const StripPoint& q : pts)
    if (q.s >= from && q.s < s0 + 2 * p.bin)
    {
      edge = edge || q.edge;
      cut = cut || q.cut;
    }
  if (cut && !edge && cross_lo < 0)
  {
    int before = 0;
    for (const Eigen::Vector2d& xy : free_xy)
    {
      const double s = u.dot(xy);
      before += s >= s0 - 2 * p.bin && s < s0 && std::abs(n.dot(xy) - offset) <= free_half;
    }
    edge = before < p.min_bin_px;
  }
  res.left_end_visible = !edge;
  const Eigen::Vector2d lateral = offset * n;
  res.left_end.head<2>() = lateral + s0 * u;
  res.left_end.z() = base_z;
  // Free spot: after the last brick of the leftmost run on the layer; stretches not seen after a
  // brick move the start to where the free layer is seen again (never a spot in the unseen),
  // unless an earlier frame saw the bricks end there.
  double start = s0;
  bool pending = false;  // a brick was seen and its end is not confirmed yet
  bool anchored = res.left_end_visible;  // the free stretch's left border is seen in this frame
  Occ prev = Occ::FREE;
  bool end_remembered = false;  // the last occupied bin is remembered, not seen now
  int unseen_bins = 0;  // unknown bins in a row since the free stretch's last free bin
  double spot_start = start;      // the spot's free stretch begins here ...
  bool spot_anchored = anchored;  // ... and its left border is seen
  // Each bin of the run: free (median level = the layer's base), occupied (on the layer or above)
  // or unknown (too few pixels seen).  Shorter runs of occupied bins than min_brick_bins are noise
  // (the 8 x 8 minimum of the stereo error lifts a few pixels): a brick is >= 0.3 m long.
  std::vector<Occ> occ(nb, Occ::UNKNOWN), remembered(nb, Occ::UNKNOWN);
  for (int b = std::max(0, binOf(s0)); b <= best_last; ++b)
  {
    Bin& bn = bins[b];
    if (int(bn.levels.size()) < p.min_bin_px)
      continue;
    std::nth_element(bn.levels.begin(), bn.levels.begin() + bn.levels.size() / 2, bn.levels.end());
    const int med = bn.levels[bn.levels.size() / 2];
    occ[b] = med >= layer ? Occ::OCCUPIED : med == layer - 1 ? Occ::FREE : Occ::UNKNOWN;
  }
  for (int b = 0; b < nb;)
  {
    int e = b;
    while (e < nb && occ[e] == Occ::OCCUPIED)
      ++e;
    if (e - b < p.min_brick_bins)
      for (int k = b; k < e; ++k)
        occ[k] = Occ::UNKNOWN;
    b = std::max(e, b + 1);
  }
  // What this frame saw (for the memory), then the stretches unseen now from the memory: the leg
  // and the carried brick hide the channel right under the UAV, where an earlier frame saw it.
  const Eigen::Vector2d lateral_axis = offset * n;
  for (int b = std::max(0, binOf(s0)); b <= best_last; ++b)
    if (occ[b] != Occ::UNKNOWN)
    {
      SeenBin e;
      e.xy = lateral_axis + (s_lo + (b + 0.5) * p.bin) * u;
      e.occupied = occ[b] == Occ::OCCUPIED;
      e.t = ctx ? ctx->t : 0.0;
      res.observed.push_back(e);
    }
  if (ctx)
  {
    std::vector<double> when(nb, -INFINITY);
    for (const SeenBin& e : ctx->seen)
    {
      if (!(e.t >= ctx->t - p.memory) || std::abs(n.dot(e.xy) - offset) > 0.1)
        continue;
      const int b = binOf(u.dot(e.xy));
      if (b < std::max(0, binOf(s0)) || b > best_last || occ[b] != Occ::UNKNOWN || e.t <= when[b])
        continue;
      when[b] = e.t;
      remembered[b] = e.occupied ? Occ::OCCUPIED : Occ::FREE;
    }
    for (int b = 0; b < nb; ++b)
      if (occ[b] == Occ::UNKNOWN)
        occ[b] = remembered[b];
  }

  for (int b = std::max(0, binOf(s0)); b <= best_last; ++b)
  {
    const Bin& bn = bins[b];
    const Occ o = occ[b];
    const double b_lo = s_lo + b * p.bin, b_hi = b_lo + p.bin;
    if (o == Occ::OCCUPIED)
    {
      // (after_last_run: a brick after a free stretch that held the spot takes it on beyond,
      // unless another wall crosses there: the W neighbour's bricks at the channel's far end)
      if (res.spot && bn.crossing > 0)
        break;
      res.spot = false;
      // (a remembered bin has no pixels now: the brick reaches its end)
      const bool from_memory = remembered[b] == Occ::OCCUPIED;
      start = std::max(start, from_memory ? b_hi : std::min(b_hi, bn.rowEnd()));
      pending = true;
      anchored = false;
      end_remembered = from_memory;
    }
    else if (o == Occ::FREE && pending)
    {
      // The floor right behind the bricks' far end (seen from the camera) lies in their own
      // shadow: an unseen stretch no longer than that still shows where the row ends (the top's
      // edge); no brick can hide there (its top would be seen).
      const double s_cam = u.dot(f.world_T_cam.translation().head<2>());
      const double above_top = f.world_T_cam.translation().z() - (base_z + p.layer_height);
      const double shadow = p.layer_height * std::max(0.0, start - s_cam) / std::max(0.1, above_top);
      if (prev == Occ::UNKNOWN && b_lo - start > shadow + p.bin)
      {
        // The end of the bricks was not seen in this frame: where an earlier frame of this
        // request saw it, if that lies in the unseen stretch; else where the free layer shows.
        const double s_re = ctx && ctx->has_row_end ? u.dot(ctx->row_end) : -INFINITY;
        start = s_re >= start - p.bin && s_re <= b_lo + p.bin ? std::max(start, s_re) : std::max(start, b_lo);
      }
      else if (!end_remembered && remembered[b] != Occ::FREE)
      {
        res.row_end_seen = true;
        res.row_end = lateral + start * u;
        anchored = true;
      }
      // (else the row's end is where earlier frames saw it: a spot, not complete)
      pending = false;
    }
    else if (o == Occ::UNKNOWN && !pending && ++unseen_bins >= p.min_brick_bins && p.strict_unseen)
    {
      // A stretch not seen long enough to hide a brick (e.g. under the carried brick) is never
      // part of the free stretch: it restarts after it, its left border unseen.  Shorter gaps
      // (stereo holes) do not end it, but a spot never ends in the unseen.
      start = std::max(start, b_hi);
      anchored = false;
    }
    if (o != Occ::UNKNOWN)
      unseen_bins = 0;
    if (o != Occ::UNKNOWN)
      prev = o;
    else if (pending)
      prev = Occ::UNKNOWN;
    if (!res.spot && !pending && (o == Occ::FREE || !p.strict_unseen) && b_hi - start >= length + p.end_gap)
    {
      res.spot = true;
      spot_start = start;
      spot_anchored = anchored;
      if (!p.after_last_run)
        break;
    }
  }
  if (res.spot)
  {
    start = spot_start;
    anchored = spot_anchored;
  }
  if (!res.spot && p.open_end > 0 && !pending && best_last >= 0)
  {
    // The wall run reaches the image border at its far end: the channel continues beyond the
    // view, and after the row's end it is free (filled from the start end).
    const double s_far = s_lo + (best_last + 1) * p.bin;
    bool open = false;
    for (const StripPoint& q : pts)
      open = open || (q.edge && q.s >= s_far - 2 * p.bin);
    if (open && s_far - start >= p.open_end + p.end_gap)
      res.spot = res.open_ended = true;
  }
  if (!res.spot)
    return res;
  res.complete = anchored;
  res.position.head<2>() = lateral + (start + p.end_gap + 0.5 * length) * u;
  res.position.z() = base_z;
  return res;
}

}  // namespace vision
}  // namespace wall_building

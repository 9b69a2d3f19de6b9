// The channel strip of the place detector (paper Sec. 7.1; docs/detectors.md "Place detection"):
// the straight band of the wall's width holding the most wall pixels, refined on its mid-line.
#include <algorithm>
#include <cmath>

#include "wall_building/vision/place_detector.h"

namespace wall_building
{
namespace vision
{
namespace
{
/// Score of the best window of `width` [m] across the points' lateral coordinates n.xy: the points
/// inside minus twice those in the `flank` [m] bands either side (a strip tilted against the wall
/// leaves it along its length and gathers flank points; the true one has none beside it).
/// `offset`: the window's centre.
double bestWindow(const std::vector<Eigen::Vector2d>& xy, const Eigen::Vector2d& n, double width, double flank,
                  std::vector<int>& hist, double& offset)
{
  const double res = 0.01;
  double lo = INFINITY, hi = -INFINITY;
  for (const Eigen::Vector2d& p : xy)
  {
    const double l = n.dot(p);
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  const int gw = int(std::lround(0.04 / res));  // the edges' pixel scatter (one reduced pixel)
  const int fw = int(std::lround(flank / res)), ww = std::max(1, int(std::lround(width / res)));
  const int nb = int((hi - lo) / res) + 1 + 2 * (fw + gw);
  hist.assign(size_t(nb) + 1, 0);  // cumulative counts: hist[i] = points in bins < i
  for (const Eigen::Vector2d& p : xy)
    ++hist[size_t(std::min(nb - 1, int((n.dot(p) - lo) / res) + fw + gw)) + 1];
  for (int i = 1; i <= nb; ++i)
    hist[i] += hist[i - 1];
  const auto count = [&](int a, int b) { return hist[std::max(0, std::min(nb, b))] - hist[std::max(0, std::min(nb, a))]; };
  double best = -INFINITY;
  for (int t = 0; t + ww <= nb; ++t)
  {
    const double sc = count(t, t + ww) - 2.0 * (count(t - gw - fw, t - gw) + count(t + ww + gw, t + ww + gw + fw));
    if (sc > best)
    {
      best = sc;
      offset = lo + (t - fw - gw + 0.5 * ww) * res;
    }
  }
  return best;
}
}  // namespace

bool findStrip(const std::vector<Eigen::Vector2d>& xy, double width, double centre, double half_range, double step,
               double& axis, double& offset, const std::vector<uint8_t>* unseen_next, double edge_inset,
               const std::vector<int>* levels, double top_width)
{
  const bool by_level = levels && levels->size() == xy.size() && top_width > 0;
  if (xy.size() < 5 || !(width > 0) || !(step > 0))
    return false;
  std::vector<int> hist;
  double best = -INFINITY;
  const int na = std::max(1, int(std::floor(2 * half_range / step + 1e-9)) + 1);
  for (int k = 0; k < na; ++k)
  {
    const double a = centre - half_range + k * step;
    double off = 0;
    const double c = bestWindow(xy, Eigen::Vector2d(-std::sin(a), std::cos(a)), width, 0.1, hist, off);
    if (c > best)
    {
      best = c;
      axis = a;
      offset = off;
    }
  }
  // Refinement: the mid-line of the strip (half-way between its two long edges, so a strip cut
  // obliquely by the mask or the image border does not tilt it), fitted along the strip.
  const double bin = 0.05;
  const double sel = 0.5 * width + 0.08;  // wide enough to hold a strip tilted at the search's step
  for (int it = 0; it < 5; ++it)
  {
    const Eigen::Vector2d u(std::cos(axis), std::sin(axis)), n(-u.y(), u.x());
    double s_lo = INFINITY, s_hi = -INFINITY;
    for (const Eigen::Vector2d& p : xy)
      if (std::abs(n.dot(p) - offset) <= sel)
      {
        s_lo = std::min(s_lo, u.dot(p));
        s_hi = std::max(s_hi, u.dot(p));
      }
    if (!(s_hi - s_lo >= 3 * bin))
      break;
    const int nb = int((s_hi - s_lo) / bin) + 1;
    std::vector<double> lo(nb, INFINITY), hi(nb, -INFINITY);
    std::vector<uint8_t> lo_cut(nb, 0), hi_cut(nb, 0), crossed(nb, 0);
    // The cross-section of a bin is that of its highest surface: the wall block's top (level 0,
    // `width`) or a row of bricks in it (level >= 1, `top_width`).  Over a brick row the block's
    // lips beside the bricks are no edge to trust: the camera, beside the body, sees the near lip
    // and not the far one behind the 0.2 m bricks, which pulled the mid-line toward the camera
    // (full trial seed 2, session 14: layer-2 spots 0.03-0.06 m right of the axis, 4 of 5 bounced).
    // (A level counts only with a quarter of the bin's points at least: a few returns of the sloped
    // acrylic wings, at their top 0.1 m above the floor, are classed as a layer's top now and then.)
    constexpr int kLevels = 5;
    std::vector<int> top(nb, 0), count(size_t(nb) * kLevels, 0);
    if (by_level)
    {
      for (size_t i = 0; i < xy.size(); ++i)
        if (std::abs(n.dot(xy[i]) - offset) <= sel)
        {
          const int b = std::min(nb - 1, int((u.dot(xy[i]) - s_lo) / bin));
          ++count[size_t(b) * kLevels + size_t(std::clamp((*levels)[i], 0, kLevels - 1))];
        }
      for (int b = 0; b < nb; ++b)
      {
        int total = 0;
        for (int k = 0; k < kLevels; ++k)
          total += count[size_t(b) * kLevels + k];
        for (int k = kLevels - 1; k > 0 && top[b] == 0; --k)
          if (4 * count[size_t(b) * kLevels + k] >= total && count[size_t(b) * kLevels + k] >= 2)
            top[b] = k;
      }
    }
    for (size_t i = 0; i < xy.size(); ++i)
    {
      const Eigen::Vector2d& p = xy[i];
      const double lp = n.dot(p) - offset;
      const double sp = u.dot(p);
      if (std::abs(lp) > sel)
      {
        if (std::abs(lp) < sel + 0.25 && sp >= s_lo && sp <= s_hi)
          crossed[std::min(nb - 1, int((sp - s_lo) / bin))] = 1;
        continue;
      }
      const int b = std::min(nb - 1, int((sp - s_lo) / bin));
      if (by_level && std::clamp((*levels)[i], 0, kLevels - 1) != top[b])
        continue;
      const uint8_t cut = unseen_next && (*unseen_next)[i];
      if (lp < lo[b])
      {
        lo[b] = lp;
        lo_cut[b] = cut;
      }
      if (lp > hi[b])
      {
        hi[b] = lp;
        hi_cut[b] = cut;
      }
    }
    // A bin with the cross-section of one wall: both edges seen (not cut by the mask, invalid
    // depth or the image border), nothing beyond them (noise) nor beside them (a crossing neighbour).
    std::vector<double> bs, bm;
    const auto width_of = [&](int b) { return top[b] > 0 ? top_width : width; };
    for (int b = 0; b < nb; ++b)
      if (hi[b] - lo[b] >= 0.6 * width_of(b) && hi[b] - lo[b] <= width_of(b) + 0.1 && !lo_cut[b] && !hi_cut[b] &&
          !crossed[b])
      {
        bs.push_back(s_lo + (b + 0.5) * bin);
        bm.push_back(0.5 * (lo[b] + hi[b]));
      }
    // And the bins showing one edge, the other hidden (next to the carried brick's shadow): the
    // mid-line at half the width from the seen edge.  (A long brick held off the body's axis
    // toward the camera shadows the far edge across the whole view: no bin showed both edges and
    // the strip kept the search's best window, tilted by the shadow's perspective: full ROS trial
    // seed 3, BLUE spots -0.05..-0.09 m across, 5 of 6 BLUE bricks bounced off the channel.)
    if (edge_inset >= 0)
    {
      for (int b = 0; b < nb; ++b)
        if (hi[b] - lo[b] >= 0.25 * width_of(b) && hi[b] - lo[b] <= width_of(b) + 0.1 && lo_cut[b] != hi_cut[b] &&
            !crossed[b])
        {
          const double half_seen = 0.5 * width_of(b) - edge_inset;
          bs.push_back(s_lo + (b + 0.5) * bin);
          bm.push_back(lo_cut[b] ? hi[b] - half_seen : lo[b] + half_seen);
        }
    }
    double sw = 0, ss = 0, sm = 0, sss = 0, ssm = 0;
    for (int pass = 0; pass < 2; ++pass)
    {
      double slope = 0, icept = 0;
      if (pass == 1)
      {
        const double det1 = sw * sss - ss * ss;
        if (!(det1 > 1e-9))
          break;
        slope = (sw * ssm - ss * sm) / det1;
        icept = (sm - slope * ss) / sw;
      }
      sw = ss = sm = sss = ssm = 0;
      for (size_t i = 0; i < bs.size(); ++i)
      {
        if (pass == 1 && std::abs(bm[i] - icept - slope * bs[i]) > 0.04)  // outlier bins of the first fit
          continue;
        sw += 1;
        ss += bs[i];
        sm += bm[i];
        sss += bs[i] * bs[i];
        ssm += bs[i] * bm[i];
      }
    }
    const double det = sw * sss - ss * ss;
    if (sw < 3 || !(det > 1e-9))
      break;
    const double slope = (sw * ssm - ss * sm) / det, icept = (sm - slope * ss) / sw;
    // The mid-line l = icept + slope * s in the old frame: rotate by atan(slope).
    // The axis stays within the searched range (a short strip's fitted slope is noisy).
    const double da = std::clamp(std::remainder(axis + std::atan(slope) - centre, 2 * M_PI), -half_range, half_range) -
                      std::remainder(axis - centre, 2 * M_PI);
    const Eigen::Vector2d p0 = (ss / sw) * u + (offset + icept + slope * ss / sw) * n;  // a point on it
    axis += da;
    offset = Eigen::Vector2d(-std::sin(axis), std::cos(axis)).dot(p0);
    if (std::abs(da) < 1e-4)
      break;
  }
  return true;
}

}  // namespace vision
}  // namespace wall_building

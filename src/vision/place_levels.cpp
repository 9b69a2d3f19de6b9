// The place detector's surface levels (paper Sec. 7.1; docs/detectors.md "The surface levels"):
// the channel floor and the brick layers' tops lie on a comb of period one brick height.
#include <algorithm>
#include <cmath>
#include <limits>

#include "wall_building/vision/place_detector.h"

namespace wall_building
{
namespace vision
{
double floorLevel(const std::vector<float>& zs, double lo, double hi, double period, double expected, int max_level,
                  double tooth)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(period > 0) || !(tooth > 0) || !(hi > lo))
    return nan;
  // The comb's phase: the one holding most altitudes within +-tooth of a tooth (the tops of every
  // level at once; a side face spreads evenly over the phases, the wings' tops lie half-way).
  const double res = 0.005;
  const int np = std::max(1, int(std::lround(period / res))), w = int(std::lround(tooth / res));
  std::vector<int> ph(size_t(np), 0);
  for (float z : zs)
    if (z >= lo && z < hi)
      ++ph[size_t(std::min(np - 1, int(std::fmod(z - lo, period) / res)))];
  int best_phase = -1, best = 0;
  for (int i = 0; i < np; ++i)
  {
    int c = 0;
    for (int j = -w; j <= w; ++j)
      c += ph[size_t(((i + j) % np + np) % np)];
    if (c > best)
    {
      best = c;
      best_phase = i;
    }
  }
  if (best_phase < 0)
    return nan;
  // (the window's centre of mass: a plateau of equal windows around one narrow peak starts at its edge)
  double sj = 0;
  for (int j = -w; j <= w; ++j)
    sj += j * ph[size_t(((best_phase + j) % np + np) % np)];
  // The lowest tooth holding at least a quarter of the fullest one's altitudes: the channel floor or,
  // when layer 1 fills the view, its top (the expected floor tells which), refined to their median.
  const double t0 = lo + (best_phase + sj / best + 0.5) * res;
  const int nt = int((hi - t0) / period) + 1;
  std::vector<std::vector<float>> teeth(size_t(std::max(1, nt)));
  size_t full = 0;
  for (float z : zs)
  {
    if (!(z >= lo - tooth && z < hi + tooth))
      continue;
    const int k = int(std::lround((z - t0) / period));
    if (k >= 0 && k < nt && std::abs(z - t0 - k * period) <= tooth)
    {
      teeth[size_t(k)].push_back(z);
      full = std::max(full, teeth[size_t(k)].size());
    }
  }
  for (std::vector<float>& t : teeth)
    if (!t.empty() && 4 * t.size() >= full)
    {
      std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
      const double low = t[t.size() / 2];
      const int level = std::clamp(int(std::lround((low - expected) / period)), 0, max_level);
      return low - level * period;
    }
  return nan;
}

}  // namespace vision
}  // namespace wall_building

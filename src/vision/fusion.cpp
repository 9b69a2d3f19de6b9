#include "wall_building/vision/fusion.h"

#include <cmath>

namespace wall_building
{
namespace vision
{
std::vector<Detection> fuseBricks(const std::vector<Detection>& colour, const std::vector<Detection>& depth,
                                  const FusionParams& p)
{
  std::vector<Detection> out;
  std::vector<uint8_t> used(depth.size(), 0);
  for (const Detection& c : colour)
  {
    int best = -1;
    double bd = p.match_distance;
    for (size_t j = 0; j < depth.size(); ++j)
    {
      if (used[j] || (depth[j].type != TYPE_UNKNOWN && depth[j].type != c.type))
        continue;
      const double d = (depth[j].position - c.position).head<2>().norm();
      if (d < bd)
      {
        bd = d;
        best = int(j);
      }
    }
    if (best < 0)
    {
      out.push_back(c);
      continue;
    }
    used[best] = 1;
    const Detection& d = depth[best];
    const double w = c.weight + d.weight;
    Detection f = c;
    f.position = (c.weight * c.position + d.weight * d.position) / w;
    // Headings are mod pi: average the doubled angles.
    const double sx = c.weight * std::cos(2 * c.heading) + d.weight * std::cos(2 * d.heading);
    const double sy = c.weight * std::sin(2 * c.heading) + d.weight * std::sin(2 * d.heading);
    f.heading = wrapHalf(0.5 * std::atan2(sy, sx));
    f.weight = std::min(1.0, w);
    f.source = SOURCE_FUSED;
    out.push_back(f);
  }
  for (size_t j = 0; j < depth.size(); ++j)
    if (!used[j] && depth[j].type != TYPE_UNKNOWN)
      out.push_back(depth[j]);
  return out;
}

}  // namespace vision
}  // namespace wall_building

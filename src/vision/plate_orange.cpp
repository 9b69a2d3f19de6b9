// ORANGE bricks (no Table 1 row, paper Sec. 5.3: "ORANGE by its length/plate layout"): three
// white plates 0.805 m apart along the 1.8 m brick (src/wall_building/arena/constants.py).  A
// plate with a partner plate on both sides along one axis is the middle one; a plate with two
// plates on one side and brick top without a plate on the other is an end plate, the brick's
// centre one spacing further.  The colour around the plates cannot tell: seen obliquely, the side
// face of the next brick of a row hides the 0.2 m gap between the bricks.
#include <cmath>

#include "wall_building/vision/plate_detector.h"
#include "wall_building/vision/shapes.h"

namespace wall_building
{
namespace vision
{
int PlateDetector::whiteAt(const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& w) const
{
  // The plate's middle and four points 3 cm from it (plates are 0.19 x 0.15 m).
  static const double off[5][2] = { { 0, 0 }, { 0.03, 0 }, { -0.03, 0 }, { 0, 0.03 }, { 0, -0.03 } };
  int seen = 0, white = 0;
  for (const auto& o : off)
  {
    double row, col;
    if (!model_.rayToPixel(cam_T_world * (w + Eigen::Vector3d(o[0], o[1], 0)), row, col))
      continue;
    const int r = int(std::lround(row)), c = int(std::lround(col));
    if (r < 0 || c < 0 || r >= mask_.rows || c >= mask_.cols || !in_lens_[size_t(r) * mask_.cols + c])
      continue;
    ++seen;
    white += mask_.at<uint8_t>(r, c) != 0;
  }
  if (seen < 3)
    return -1;
  return 2 * white >= seen ? 1 : 0;
}

void PlateDetector::orangeBricks(const Eigen::Isometry3d& cam_T_world, const std::vector<Plate>& plates, double ground_z,
                                 std::vector<Detection>& out) const
{
  const double s = p_.orange_spacing;
  std::vector<Detection> found;
  for (const Plate& pl : plates)
  {
    if (pl.colour != TYPE_ORANGE)
      continue;
    const double z = ground_z + p_.plate_height + BRICK_HEIGHT * (pl.layer - 1);
    const Eigen::Vector3d c(pl.centre.x(), pl.centre.y(), z);
    Detection d;
    bool ok = false;
    // Orange plates are nearly square: try both axes of the plate.
    for (int k = 0; k < 2 && !ok; ++k)
    {
      const double a = pl.heading + k * M_PI / 2;
      const Eigen::Vector3d u(std::cos(a), std::sin(a), 0);
      const int plus = whiteAt(cam_T_world, c + s * u), minus = whiteAt(cam_T_world, c - s * u);
      if (plus == 1 && minus == 1)
      {
        d.position = c;
        d.heading = wrapHalf(a);
        ok = true;
        continue;
      }
      for (int sign = -1; sign <= 1 && !ok; sign += 2)
      {
        const Eigen::Vector3d dir = double(sign) * u;
        if (whiteAt(cam_T_world, c + s * dir) == 1 && whiteAt(cam_T_world, c + 2 * s * dir) == 1 &&
            whiteAt(cam_T_world, c - s * dir) == 0)
        {
          d.position = c + s * dir;
          d.heading = wrapHalf(a);
          ok = true;
        }
      }
    }
    if (!ok)
      continue;
    d.type = TYPE_ORANGE;
    d.length = brickLength(TYPE_ORANGE);
    d.source = SOURCE_COLOUR;
    d.weight = outlineWeight(pl.outline);
    d.position.z() = ground_z + (pl.layer - 0.5) * BRICK_HEIGHT;
    // The plates of one brick give one detection (weights add up to at most 1).
    bool merged = false;
    for (Detection& f : found)
      if ((f.position - d.position).head<2>().norm() < 0.3)
      {
        const double w = f.weight + d.weight;
        f.position = (f.weight * f.position + d.weight * d.position) / w;
        f.weight = std::min(1.0, w);
        merged = true;
      }
    if (!merged)
      found.push_back(d);
  }
  out.insert(out.end(), found.begin(), found.end());
}

}  // namespace vision
}  // namespace wall_building

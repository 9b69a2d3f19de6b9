// ORANGE bricks (no Table 1 row, paper Sec. 5.3: "ORANGE by its length/plate layout"): three
// white plates 0.805 m apart along the 1.8 m brick (src/wall_building/arena/constants.py).  A
// plate with a partner plate on both sides along one axis is the middle one; a plate with two
// plates on one side and brick top without a plate on the other is an end plate, the brick's
// centre one spacing further.  The colour around the plates cannot tell: seen obliquely, the side
// face of the next brick of a row hides the 0.2 m gap between the bricks.  Only when partner
// plates are out of view and the plate is seen steeper than 45 deg (the gaps visible) does the
// colour around the plate decide.
#include <algorithm>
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

bool PlateDetector::orangeByColour(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Plate& pl, double top_z,
                                   Detection& d)
{
  // Orange brick along a direction: continuous from just beyond the plate (0.13 m from its centre:
  // the plate is 0.19 m long) -- the next brick of a row starts 0.2 m beyond an end plate.
  bool dir_ok[4];
  int ndir = 0;
  for (int k = 0; k < 4; ++k)
  {
    const double a = pl.heading + k * M_PI / 2;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    int hits = 0;
    bool near_ok = true;
    for (double r : { 0.13, 0.2, 0.3, 0.4, 0.5 })
    {
      const Eigen::Vector2d q = pl.centre + r * u;
      const bool o = sampleType(bgr, cam_T_world, Eigen::Vector3d(q.x(), q.y(), top_z)) == TYPE_ORANGE;
      hits += o;
      if (r < 0.25 && !o)
        near_ok = false;
    }
    dir_ok[k] = near_ok && hits >= 4;
    ndir += dir_ok[k];
  }
  for (int k = 0; k < 2; ++k)
    if (ndir == 2 && dir_ok[k] && dir_ok[k + 2])
    {
      d.position.head<2>() = pl.centre;
      d.heading = wrapHalf(pl.heading + k * M_PI / 2);
      return true;
    }
  for (int k = 0; k < 4; ++k)
    if (ndir == 1 && dir_ok[k])
    {
      const double a = pl.heading + k * M_PI / 2;
      d.position.head<2>() = pl.centre + p_.orange_spacing * Eigen::Vector2d(std::cos(a), std::sin(a));
      d.heading = wrapHalf(a);
      return true;
    }
  return false;
}

void PlateDetector::orangeBricks(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& cam,
                                 const std::vector<Plate>& plates, double ground_z, bool grasp, std::vector<Detection>& out)
{
  const double s = p_.orange_spacing;
  // A partner plate is white at the spacing and not a plate typed as another brick's (in the UGV
  // stack a BLUE brick's plate lies 0.8 m beyond an ORANGE end plate: the end plate looked like a
  // middle one, a second ORANGE brick 0.8 m along the first).
  // Compared on the plane of w: a plate lies on the ray through its centre on its layer's plane.
  const double z0 = ground_z + p_.plate_height, H = cam.z();
  const auto partner = [&](const Eigen::Vector3d& w) {
    for (const Plate& o : plates)
    {
      if (o.colour == TYPE_ORANGE || o.colour == TYPE_UNKNOWN)
        continue;
      const double zo = z0 + BRICK_HEIGHT * (std::max(1, o.layer) - 1);
      const Eigen::Vector2d on_w = cam.head<2>() + (o.centre - cam.head<2>()) * ((H - w.z()) / (H - zo));
      // Within the other plate (its minimal rectangle, 4 cm of blur around it).
      const Eigen::Vector2d d = w.head<2>() - on_w, a(std::cos(o.heading), std::sin(o.heading));
      const double hl = o.length > 0 ? 0.5 * o.length + 0.04 : 0.12, hw = o.width > 0 ? 0.5 * o.width + 0.04 : 0.12;
      if (std::abs(a.dot(d)) <= hl && std::abs(a.x() * d.y() - a.y() * d.x()) <= hw)
        return 0;
    }
    return whiteAt(cam_T_world, w);
  };
  // The layout on the plane of a plate on a k-brick stack: partners at the true spacing there.
  const auto layout = [&](const Eigen::Vector3d& c, double heading, bool axis_known, Detection& d) {
    // Orange plates are nearly square: the brick's axis from its colour (1.8 x 0.2 m), both axes
    // only when that did not tell (the UGV stack's two ORANGE pillars stand 0.75 m apart across,
    // seen obliquely their plates were taken for partners across the brick).
    for (int k = 0; k < (axis_known ? 1 : 2); ++k)
    {
      const double a = heading + k * M_PI / 2;
      const Eigen::Vector3d u(std::cos(a), std::sin(a), 0);
      if (partner(c + s * u) == 1 && partner(c - s * u) == 1)
      {
        d.position = c;
        d.heading = wrapHalf(a);
        return true;
      }
      for (int sign = -1; sign <= 1; sign += 2)
      {
        const Eigen::Vector3d dir = double(sign) * u;
        if (partner(c + s * dir) == 1 && partner(c + 2 * s * dir) == 1 && partner(c - s * dir) == 0)
        {
          d.position = c + s * dir;
          d.heading = wrapHalf(a);
          return true;
        }
      }
    }
    return false;
  };
  const int layers = p_.height.enabled ? std::max(1, p_.height.max_layers) : 1;
  std::vector<Detection> found;
  for (const Plate& pl : plates)
  {
    if (pl.colour != TYPE_ORANGE || pl.layer == 0)
      continue;
    Detection d;
    bool ok = false;
    int layer = 1, consistent = 0;
    // Each layer: the layout on its plane, confirmed by the stack's silhouette with the brick's
    // centre and axis it gives (plate_layer.cpp; a plate alone does not tell where the 1.8 m brick
    // lies around it).  Scanning, more than one consistent layer is no answer.  Near the nadir the
    // silhouette cannot tell (layer 1).  The silhouette depends only on where the layout puts the
    // brick around the plate, so each placement is tested once.
    const int top_layer = (cam.head<2>() - pl.centre).norm() < p_.height.min_offset ? 1 : layers;
    struct Tried
    {
      double off, heading;
      int L;
    };
    std::vector<Tried> tried;
    for (int k = 1; k <= top_layer && H - z0 - BRICK_HEIGHT * (k - 1) > 0.05; ++k)
    {
      const double z = z0 + BRICK_HEIGHT * (k - 1);
      const Eigen::Vector2d ck = cam.head<2>() + (pl.centre - cam.head<2>()) * ((H - z) / (H - z0));
      Detection dk;
      if (!layout(Eigen::Vector3d(ck.x(), ck.y(), z), pl.heading, pl.axis_known, dk))
        continue;
      if (layers > 1)
      {
        Plate q = pl;
        q.heading = dk.heading;
        self_ = pl.centre;
        const double off = Eigen::Vector2d(std::cos(dk.heading), std::sin(dk.heading)).dot(dk.position.head<2>() - ck);
        int L = -1;
        for (const Tried& t : tried)
          if (std::abs(t.off - off) < 0.05 && halfAngleDiff(t.heading, dk.heading) < 1e-6)
            L = t.L;
        if (L < 0)
        {
          L = layerFromSilhouette(bgr, cam_T_world, cam, q, TYPE_ORANGE, z0, off, 0.5 * brickLength(TYPE_ORANGE));
          tried.push_back({ off, dk.heading, L });
        }
        if (L != k && !(L == 0 && grasp && k == 1))
          continue;
      }
      if (++consistent == 1)
      {
        d = dk;
        layer = k;
        ok = true;
      }
      // The lowest (grasping), or ground seen beside a brick on the ground: a taller stack under
      // this plate would hide it whatever the layout on its plane.
      if (grasp || k == 1)
        break;
    }
    if (consistent > 1)
      ok = false;
    // Grasping, partner plates out of view (or under the gripper): seen steeper than 45 deg the 0.2 m gaps
    // between bricks are visible, so the colour around the plate tells.
    const double top = z0 - p_.plate_height + BRICK_HEIGHT;
    if (!ok && grasp && (cam.head<2>() - pl.centre).norm() < cam.z() - top)
      ok = orangeByColour(bgr, cam_T_world, pl, top, d);
    if (!ok)
      continue;
    d.type = TYPE_ORANGE;
    d.length = brickLength(TYPE_ORANGE);
    d.source = SOURCE_COLOUR;
    d.weight = outlineWeight(pl.outline);
    d.position.z() = ground_z + (layer - 0.5) * BRICK_HEIGHT;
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

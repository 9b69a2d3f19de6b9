// The layer of a plate from the colour image (plates on the UGV pillars, 0.6-0.8 m; paper Sec. 5.2
// puts every plate on the 0.2 m plane).  Seen off the nadir, a stack of k bricks shows its top and
// the side faces turned to the camera; on the plane z0 of a layer-1 plate they form one convex
// silhouette that reaches from the plate towards the nadir further the taller the stack.  The
// silhouette of each hypothesis k is predicted exactly (the rays through the plane that meet the
// k-brick prism under the plate), and the image is sampled in the bands by which hypothesis k
// exceeds hypothesis k - 1, on three lines from the plate towards the nadir:
//  - ground (bright, saturated, not a brick colour: sand) in band k: a k-stack would hide it, so
//    the layer is k - 1 (2 pixels: a single blended edge pixel proves nothing);
//  - the brick's colour: a side face of at least k bricks, unless it lies on the top of another
//    brick of that colour whose plate was found (a neighbour in the UAV stack's rows: seen
//    obliquely its top bridges the gap and would read as a side face);
//  - anything else (another brick's colour or plate, grey or dark structures such as the UAV's
//    own legs, out of view): the side is hidden.
// Only ground ends the test with a confirmed layer.  A plate whose height stays unconfirmed is
// not reported while scanning (its position could be off by the parallax of the tallest stack,
// 0.17 m per m from the nadir at 4.5 m); while grasping it stays on layer 1 (Alg. 2's plane: the
// tracked brick is near the nadir, and the brick requested is the one the map put there).
#include <algorithm>
#include <cmath>

#include "wall_building/vision/plate_detector.h"

namespace wall_building
{
namespace vision
{
namespace
{
/// A brick footprint on the ground: centre, unit axis, half length and half width [m].
struct Footprint
{
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), u = Eigen::Vector2d::UnitX();
  double hl = 0, hw = 0;
};

/// True when the camera ray through X (plane z0; camera above N at height H) meets the prism
/// `f` x [ground, top]: the ray's points at the heights ground..top, seen from above, form the
/// segment a..b, which must cross the footprint (slab test in the footprint's axes).
bool rayHitsPrism(const Eigen::Vector2d& N, double H, double z0, const Eigen::Vector2d& X, const Footprint& f,
                  double ground, double top)
{
  const Eigen::Vector2d d = X - N;
  const Eigen::Vector2d a = N + d * ((H - ground) / (H - z0)) - f.c, b = N + d * ((H - top) / (H - z0)) - f.c;
  const Eigen::Vector2d v(-f.u.y(), f.u.x());
  const double la[2] = { f.u.dot(a), v.dot(a) }, lb[2] = { f.u.dot(b), v.dot(b) }, half[2] = { f.hl, f.hw };
  double t0 = 0, t1 = 1;
  for (int k = 0; k < 2; ++k)
  {
    const double dd = lb[k] - la[k];
    if (std::abs(dd) < 1e-12)
    {
      if (std::abs(la[k]) > half[k])
        return false;
      continue;
    }
    double s0 = (-half[k] - la[k]) / dd, s1 = (half[k] - la[k]) / dd;
    if (s0 > s1)
      std::swap(s0, s1);
    t0 = std::max(t0, s0);
    t1 = std::min(t1, s1);
    if (t0 > t1)
      return false;
  }
  return true;
}

/// Samples of one band (what hypothesis k adds to hypothesis k - 1).
struct Band
{
  int n = 0, ground = 0, own = 0;
};
}  // namespace

bool PlateDetector::ownColourOfAnother(const Eigen::Vector2d& x, uint8_t type) const
{
  if (!others_)
    return false;
  // Seen from the camera, another brick of the colour under its plate, on any stack up to the
  // tallest: the rays that meet that prism show it (its top or its side faces), not a side face
  // of the plate under test (the UGV stack's two pillars of one colour stand 0.75 m apart across;
  // seen over one, the other's side read as the first one's).  ORANGE: the plate's stretch, its
  // place in the brick unknown.
  const int K = std::max(1, std::min(6, p_.height.max_layers));
  const double zp = view_.ground + BRICK_HEIGHT * K + (p_.plate_height - BRICK_HEIGHT);
  for (const Plate& o : *others_)
  {
    if (o.colour != type || (o.centre - self_).norm() < 1e-9)
      continue;
    Footprint f;
    f.c = view_.N + (o.centre - view_.N) * ((view_.H - zp) / (view_.H - view_.z0));
    f.u = Eigen::Vector2d(std::cos(o.heading), std::sin(o.heading));
    f.hl = (type == TYPE_ORANGE ? 0.5 * o.length : 0.5 * brickLength(type)) + p_.height.other_margin;
    f.hw = 0.5 * BRICK_WIDTH + p_.height.other_margin;
    if (rayHitsPrism(view_.N, view_.H, view_.z0, x, f, view_.ground, view_.ground + BRICK_HEIGHT * K))
      return true;
  }
  return false;
}

int PlateDetector::sampleClass(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& p,
                               uint8_t type, int* pixel) const
{
  double row, col;
  if (pixel)
    *pixel = -1;
  if (!model_.rayToPixel(cam_T_world * p, row, col))
    return SAMPLE_OTHER;
  const int r = int(std::lround(row)), c = int(std::lround(col));
  if (r < 0 || c < 0 || r >= bgr.rows || c >= bgr.cols || !in_lens_[size_t(r) * bgr.cols + c] || mask_.at<uint8_t>(r, c))
    return SAMPLE_OTHER;  // out of view, or white: a plate (another brick's) or the take-off rectangle
  if (pixel)
    *pixel = r * bgr.cols + c;
  const uint8_t* px = bgr.ptr<uint8_t>(r) + 3 * c;
  const uint8_t t = classifyPixel(p_.colours, px);
  if (t == type)
    return ownColourOfAnother(p.head<2>(), type) ? SAMPLE_OTHER : SAMPLE_OWN;
  if (t != TYPE_UNKNOWN)
    return SAMPLE_OTHER;
  // Ground: saturated and not a brick colour (sand).  Grey and dark (walls, UAVs, the lens rim)
  // may stand in front of a brick and prove nothing.
  int h, s, v;
  bgrToHsv(px, h, s, v);
  return s >= p_.height.ground_min_s && v >= p_.height.ground_min_v ? SAMPLE_GROUND : SAMPLE_OTHER;
}

int PlateDetector::layerFromSilhouette(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& cam,
                                       const Plate& pl, uint8_t type, double plane_z, double centre_offset,
                                       double half_length)
{
  const PlateHeightParams& hp = p_.height;
  const int K = std::max(1, std::min(6, hp.max_layers));
  const double H = cam.z(), z0 = plane_z, ground = plane_z - p_.plate_height;
  const double plate_above_top = p_.plate_height - BRICK_HEIGHT;
  // The camera must be well above the band beyond the tallest stack.
  if (K == 1 || H - ground - BRICK_HEIGHT * (K + 1) < 0.3)
    return 1;
  const Eigen::Vector2d N = cam.head<2>(), toN = N - pl.centre;
  const double D = toN.norm();
  view_.N = N;
  view_.H = H;
  view_.z0 = z0;
  view_.ground = ground;
  // Near the nadir the side faces are too narrow to be seen (and the parallax small): Alg. 2's plane.
  if (D < hp.min_offset)
    return 1;
  const Eigen::Vector2d r = toN / D, across(-r.y(), r.x());
  const Eigen::Vector2d u(std::cos(pl.heading), std::sin(pl.heading)), v(-u.y(), u.x());
  Footprint f[8];
  const double hl = half_length;
  for (int k = 1; k <= K + 1; ++k)
  {
    // The plate's ray meets the top of a k-stack at its plate height: the stack stands there.
    const double zp = ground + BRICK_HEIGHT * k + plate_above_top;
    f[k].c = N + (pl.centre - N) * ((H - zp) / (H - z0)) + centre_offset * u;
    f[k].u = u;
    f[k].hl = hl;
    f[k].hw = 0.5 * BRICK_WIDTH;
  }
  const auto top = [&](int k) { return ground + BRICK_HEIGHT * k; };
  // Ground size of one pixel along r at the plate: the band edges are blurred by half of it.
  double r0, c0, r1, c1;
  if (!model_.rayToPixel(cam_T_world * Eigen::Vector3d(pl.centre.x(), pl.centre.y(), z0), r0, c0) ||
      !model_.rayToPixel(cam_T_world * Eigen::Vector3d(pl.centre.x() + 0.01 * r.x(), pl.centre.y() + 0.01 * r.y(), z0), r1, c1))
    return 0;
  const double px = 0.01 / std::max(1e-6, std::hypot(r1 - r0, c1 - c0));
  const double margin = 0.5 * px + hp.edge_margin, step = std::max(hp.step, px);
  // Three lines towards the nadir: through the plate and half-way to the sides of the brick's
  // middle 0.2 m (a long brick's silhouette narrows to its width beyond its end: lines further
  // out would graze its sides obliquely).
  const double side = 0.25 * BRICK_WIDTH * (std::abs(u.dot(across)) + std::abs(v.dot(across)));
  const double offsets[3] = { 0.0, side, -side };
  const double far = std::min(0.9 * D, 3.0);
  // Edge of silhouette k along line j, computed when a band needs it (most plates end at band 2):
  // the silhouette is convex and holds the line's start, so its edge is found by bisection from
  // the previous silhouette's (they grow with k).  -1: the line does not start inside it.
  double reach[3][8];
  for (int j = 0; j < 3; ++j)
    reach[j][0] = 0;
  const auto edge = [&](int j, int k) {
    const Eigen::Vector2d S = pl.centre + offsets[j] * across;
    if (reach[j][k - 1] < 0 || !rayHitsPrism(N, H, z0, S, f[k], ground, top(k)))
      return reach[j][k] = -1;
    double lo = reach[j][k - 1], hi = far;
    if (!rayHitsPrism(N, H, z0, S + lo * r, f[k], ground, top(k)))
      lo = 0;
    if (rayHitsPrism(N, H, z0, S + hi * r, f[k], ground, top(k)))
      return reach[j][k] = hi;
    for (int it = 0; it < 11; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      (rayHitsPrism(N, H, z0, S + mid * r, f[k], ground, top(k)) ? lo : hi) = mid;
    }
    return reach[j][k] = lo;
  };
  for (int j = 0; j < 3; ++j)
    edge(j, 1);
  for (int k = 2; k <= K + 1; ++k)
  {
    Band b;
    for (int j = 0; j < 3; ++j)
    {
      if (edge(j, k) < 0)
        continue;
      const Eigen::Vector2d S = pl.centre + offsets[j] * across;
      int last_ground = -1;
      for (double d = reach[j][k - 1] + margin; d <= reach[j][k] - margin; d += step)
      {
        const Eigen::Vector2d X = S + d * r;
        int pixel;
        const int c = sampleClass(bgr, cam_T_world, Eigen::Vector3d(X.x(), X.y(), z0), type, &pixel);
        ++b.n;
        b.own += c == SAMPLE_OWN;
        // Ground pixels, each counted once (two samples may fall in one pixel).
        if (c == SAMPLE_GROUND && pixel != last_ground)
        {
          ++b.ground;
          last_ground = pixel;
        }
      }
    }
    if (b.ground >= hp.min_ground_px)
      return k - 1;  // ground where a k-stack would show its side: confirmed
    if (b.n < hp.min_band_samples)
      break;  // too narrow to see
    if (b.own < hp.side_fraction * b.n)
      break;  // the side is hidden beyond k - 1 bricks
  }
  // The brick's colour runs beyond the tallest stack's silhouette (another brick of the colour on
  // the ray), or the side is hidden: the height is not observable.
  return 0;
}

}  // namespace vision
}  // namespace wall_building

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "wall_building/vision/depth_detectors.h"

namespace wall_building
{
namespace vision
{
bool prepareDepth(const ReducedGeometry& geo, const GroundParams& gp, const cv::Mat& depth,
                  const Eigen::Isometry3d& T, double altimeter, const cv::Mat* mask, DepthFrame& f)
{
  reduceMinValid(depth, geo.block(), f.reduced);
  if (mask && mask->size() == f.reduced.size() && mask->type() == CV_8UC1)
    f.reduced.setTo(0.0f, *mask == 0);
  return prepareReduced(geo, gp, T, altimeter, f);
}

bool prepareReduced(const ReducedGeometry& geo, const GroundParams& gp, const Eigen::Isometry3d& T, double altimeter,
                    DepthFrame& f)
{
  f.world_T_cam = T;
  geo.altitudes(f.reduced, T.linear().row(2).transpose(), T.translation().z(), f.z);
  f.ground = estimateGround(f.z, T.translation().z(), gp, altimeter);
  return f.ground.valid;
}

void extractRegions(const DepthFrame& f, double above, int close_px, std::vector<Region>& out, cv::Mat* binary,
                    int open_px, double max_above)
{
  out.clear();
  const int W = f.z.cols, H = f.z.rows;
  cv::Mat bin(H, W, CV_8UC1);
  const float thr = float(f.ground.ground_z + above);
  const float hi = std::isfinite(max_above) ? float(f.ground.ground_z + max_above) : INFINITY;
  for (int y = 0; y < H; ++y)
  {
    const float* z = f.z.ptr<float>(y);
    uint8_t* b = bin.ptr<uint8_t>(y);
    for (int x = 0; x < W; ++x)
      b[x] = z[x] > thr && z[x] <= hi ? 255 : 0;  // NaN: 0
  }
  // Invalid depth and what is far above the objects (the UAV's own legs) hide the edge.
  const auto hidden = [&](int y, int x) {
    const float z = f.z.at<float>(y, x);
    return std::isnan(z) || z > hi;
  };
  if (open_px > 1)  // isolated noisy pixels of the ground
    cv::morphologyEx(bin, bin, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(open_px, open_px)));
  if (close_px > 1)
    cv::morphologyEx(bin, bin, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(close_px, close_px)));
  if (binary)
    bin.copyTo(*binary);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<float> zs;
  for (auto& c : contours)
  {
    Region r;
    r.at_border.resize(c.size());
    zs.clear();
    for (size_t i = 0; i < c.size(); ++i)
    {
      const cv::Point p = c[i];
      bool b = p.x <= 0 || p.y <= 0 || p.x >= W - 1 || p.y >= H - 1;
      if (!b)  // next to invalid depth: the edge there is not the object's
        b = hidden(p.y, p.x - 1) || hidden(p.y, p.x + 1) || hidden(p.y - 1, p.x) || hidden(p.y + 1, p.x);
      r.at_border[i] = b;
      const float z = f.z.at<float>(p.y, p.x);
      if (z > thr && z <= hi)
        zs.push_back(z);
    }
    if (zs.empty())
      continue;
    std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
    r.top_z = zs[zs.size() / 2];
    r.contour = std::move(c);
    out.push_back(std::move(r));
  }
}

void regionRuns(const ReducedGeometry& geo, const DepthFrame& f, const Region& r, double plane_z,
                std::vector<std::vector<cv::Point2f>>& runs, bool& closed)
{
  runs.clear();
  for (const auto& idx : interiorRuns(r.at_border, closed))
  {
    std::vector<cv::Point2f> pts;
    pts.reserve(idx.size());
    for (int i : idx)
    {
      Eigen::Vector2d xy;
      if (geo.onPlane(r.contour[i].x, r.contour[i].y, f.world_T_cam, plane_z, xy))
        pts.emplace_back(float(xy.x()), float(xy.y()));
    }
    if (pts.size() >= 2)
      runs.push_back(std::move(pts));
  }
}

namespace
{
/// Visible extent [lo, hi] [m] of a wall along its axis through `c` on the plane z: walk the
/// closed mask from the centre both ways; pixels hidden (invalid depth, the UAV's legs) are
/// crossed for up to max_gap, `ground_px` ground pixels in a row end the wall.
void wallExtent(const ReducedGeometry& geo, const DepthFrame& f, const cv::Mat& bin, double hi_z, const Eigen::Vector3d& c,
                double heading, const WallParams& p, double& lo, double& hi)
{
  const Eigen::Isometry3d cam_T_world = f.world_T_cam.inverse();
  const Eigen::Vector3d ax(std::cos(heading), std::sin(heading), 0);
  const Eigen::Vector3d r0 = geo.ray(0, 0), r1 = geo.ray(1, 1);
  double ends[2] = { 0, 0 };
  for (int side = 0; side < 2; ++side)
  {
    const double sign = side ? 1.0 : -1.0;
    int ground = 0;
    for (double s = 0; s < 10.0; s += p.extent_step)
    {
      const Eigen::Vector3d q = cam_T_world * (c + sign * s * ax);
      if (!(q.z() > 0.1))
        break;
      const int x = int(std::lround((q.x() / q.z() - r0.x()) / (r1.x() - r0.x())));
      const int y = int(std::lround((q.y() / q.z() - r0.y()) / (r1.y() - r0.y())));
      if (x < 0 || y < 0 || x >= bin.cols || y >= bin.rows)
        break;
      const float z = f.z.at<float>(y, x);
      if (bin.at<uint8_t>(y, x))
      {
        ends[side] = s;
        ground = 0;
      }
      else if (!(std::isnan(z) || z > hi_z) || s - ends[side] > p.merge_gap)
      {
        if (++ground >= p.extent_ground_px)
          break;
      }
    }
  }
  lo = -ends[0];
  hi = ends[1];
}
/// The axis of a wall from all mask pixels of its top band (principal direction of their world
/// points within half the detection's length and `across` of its line): the band's many pixels
/// average the edge noise that the two lines keep.
void refineAxis(const ReducedGeometry& geo, const DepthFrame& f, const cv::Mat& bin, const WallParams& p, Detection& d)
{
  const Eigen::Vector2d ax(std::cos(d.heading), std::sin(d.heading)), c = d.position.head<2>();
  const double half = 0.5 * d.length - 0.3, across = 0.5 * p.pair.max_width;
  if (half <= 0.3)
    return;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d m2 = Eigen::Matrix2d::Zero();
  int n = 0;
  for (int y = 0; y < bin.rows; ++y)
    for (int x = 0; x < bin.cols; ++x)
    {
      Eigen::Vector2d w;
      if (!bin.at<uint8_t>(y, x) || !geo.onPlane(x, y, f.world_T_cam, d.position.z(), w))
        continue;
      const Eigen::Vector2d q = w - c;
      if (std::abs(ax.dot(q)) > half || std::abs(ax.x() * q.y() - ax.y() * q.x()) > across)
        continue;
      mean += q;
      m2 += q * q.transpose();
      ++n;
    }
  if (n < 20)
    return;
  mean /= n;
  const Eigen::Matrix2d cov = m2 / n - mean * mean.transpose();
  const double a = 0.5 * std::atan2(2 * cov(0, 1), cov(0, 0) - cov(1, 1));
  if (halfAngleDiff(a, d.heading) < p.pair.max_angle)
    d.heading = wrapHalf(a);
}
}  // namespace

void detectWalls(const ReducedGeometry& geo, const DepthFrame& f, const WallParams& p, std::vector<Detection>& out,
                 cv::Mat* binary)
{
  if (!f.ground.valid)
    return;
  std::vector<Region> regions;
  cv::Mat bin;
  const double hi_above = p.max_height + p.above_ground;
  extractRegions(f, p.above_ground, p.close_px, regions, &bin, p.open_px, hi_above);
  if (binary)
    bin.copyTo(*binary);
  std::vector<Detection> cand;
  std::vector<std::vector<cv::Point2f>> runs;
  std::vector<Segment> segs;
  for (const Region& r : regions)
  {
    const double height = r.top_z - f.ground.ground_z;
    if (height < p.min_height || height > p.max_height || r.contour.size() < 6)
      continue;
    bool closed = false;
    regionRuns(geo, f, r, r.top_z, runs, closed);
    segs.clear();
    for (const auto& run : runs)
      polySegments(run, closed, p.poly_eps, p.min_line, segs);
    // The 8 x 8 minimum widens what stands out by up to one reduced pixel's footprint on each of
    // its two edges (a block partly over the wall takes the wall's depth; bench wall1_2 frame 0:
    // a 0.30 m wall's edge pair 0.31-0.48 m apart, with one footprint allowed it was missed).
    PairParams pair = p.pair;
    pair.max_width += 2.0 * std::max(0.0, f.world_T_cam.translation().z() - r.top_z) * (geo.ray(1, 0) - geo.ray(0, 0)).x();
    for (size_t i = 0; i < segs.size(); ++i)
      for (size_t j = i + 1; j < segs.size(); ++j)
      {
        ParallelPair pp;
        if (!parallelPair(segs[i], segs[j], pair, pp))
          continue;
        Detection d;
        d.type = TYPE_WALL;
        d.position = Eigen::Vector3d(pp.centre.x(), pp.centre.y(), r.top_z);
        d.heading = pp.heading;
        d.length = pp.length;
        if (p.extent_step > 0)
        {
          // The pair is the part with two clean edges; the wall reaches as far as its top does.
          double lo = 0, hi = 0;
          wallExtent(geo, f, bin, f.ground.ground_z + hi_above, d.position, d.heading, p, lo, hi);
          if (hi - lo > d.length)
          {
            d.position += 0.5 * (lo + hi) * Eigen::Vector3d(std::cos(d.heading), std::sin(d.heading), 0);
            d.length = hi - lo;
          }
          refineAxis(geo, f, bin, p, d);
        }
        d.weight = 1.0;
        d.source = SOURCE_DEPTH;
        cand.push_back(d);
      }
  }
  // Longest first.  A shorter pair on the same line is a duplicate when it overlaps, and a piece
  // of the same wall when a gap of at most merge_gap separates them (the UAV's own leg or a
  // dropout cut the wall in the image): the pieces are joined.
  std::sort(cand.begin(), cand.end(), [](const Detection& a, const Detection& b) { return a.length > b.length; });
  for (const Detection& c : cand)
  {
    bool used = false;
    for (Detection& k : out)
    {
      const Eigen::Vector2d ax(std::cos(k.heading), std::sin(k.heading));
      const Eigen::Vector2d d = (c.position - k.position).head<2>();
      const double across = std::abs(ax.x() * d.y() - ax.y() * d.x()), along = ax.dot(d);
      if (halfAngleDiff(c.heading, k.heading) > 0.3 || across > p.nms_distance)
        continue;
      used = true;
      const double gap = std::abs(along) - 0.5 * (k.length + c.length);
      if (gap <= 0 || gap > p.merge_gap || across > p.merge_across || halfAngleDiff(c.heading, k.heading) > p.pair.max_angle)
        break;  // overlapping (a duplicate) or not the same wall
      const double lo = std::min(-0.5 * k.length, along - 0.5 * c.length), hi = std::max(0.5 * k.length, along + 0.5 * c.length);
      const Eigen::Vector3d mid = k.position + 0.5 * (lo + hi) * Eigen::Vector3d(ax.x(), ax.y(), 0);
      k.position = Eigen::Vector3d(mid.x(), mid.y(), (k.length * k.position.z() + c.length * c.position.z()) / (k.length + c.length));
      k.length = hi - lo;
      break;
    }
    if (!used)
      out.push_back(c);
  }
}

}  // namespace vision
}  // namespace wall_building

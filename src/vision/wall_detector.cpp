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
  f.world_T_cam = T;
  geo.altitudes(f.reduced, T.linear().row(2).transpose(), T.translation().z(), f.z);
  f.ground = estimateGround(f.z, T.translation().z(), gp, altimeter);
  return f.ground.valid;
}

void extractRegions(const DepthFrame& f, double above, int close_px, std::vector<Region>& out, cv::Mat* binary)
{
  out.clear();
  const int W = f.z.cols, H = f.z.rows;
  cv::Mat bin(H, W, CV_8UC1);
  const float thr = float(f.ground.ground_z + above);
  for (int y = 0; y < H; ++y)
  {
    const float* z = f.z.ptr<float>(y);
    uint8_t* b = bin.ptr<uint8_t>(y);
    for (int x = 0; x < W; ++x)
      b[x] = z[x] > thr ? 255 : 0;  // NaN: 0
  }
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
        b = std::isnan(f.z.at<float>(p.y, p.x - 1)) || std::isnan(f.z.at<float>(p.y, p.x + 1)) ||
            std::isnan(f.z.at<float>(p.y - 1, p.x)) || std::isnan(f.z.at<float>(p.y + 1, p.x));
      r.at_border[i] = b;
      const float z = f.z.at<float>(p.y, p.x);
      if (z > thr)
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

void detectWalls(const ReducedGeometry& geo, const DepthFrame& f, const WallParams& p, std::vector<Detection>& out,
                 cv::Mat* binary)
{
  if (!f.ground.valid)
    return;
  std::vector<Region> regions;
  extractRegions(f, p.above_ground, p.close_px, regions, binary);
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
    for (size_t i = 0; i < segs.size(); ++i)
      for (size_t j = i + 1; j < segs.size(); ++j)
      {
        ParallelPair pp;
        if (!parallelPair(segs[i], segs[j], p.pair, pp))
          continue;
        Detection d;
        d.type = TYPE_WALL;
        d.position = Eigen::Vector3d(pp.centre.x(), pp.centre.y(), r.top_z);
        d.heading = pp.heading;
        d.length = pp.length;
        d.weight = 1.0;
        d.source = SOURCE_DEPTH;
        cand.push_back(d);
      }
  }
  // Longest first; a shorter pair of the same segment is a duplicate.
  std::sort(cand.begin(), cand.end(), [](const Detection& a, const Detection& b) { return a.length > b.length; });
  for (const Detection& c : cand)
  {
    bool dup = false;
    for (const Detection& k : out)
    {
      const Eigen::Vector2d d = (c.position - k.position).head<2>();
      const Eigen::Vector2d ax(std::cos(k.heading), std::sin(k.heading));
      const double across = std::abs(ax.x() * d.y() - ax.y() * d.x()), along = std::abs(ax.dot(d));
      if (k.type == TYPE_WALL && halfAngleDiff(c.heading, k.heading) < 0.3 && across < p.nms_distance &&
          along < 0.5 * (k.length + c.length))
        dup = true;
    }
    if (!dup)
      out.push_back(c);
  }
}

}  // namespace vision
}  // namespace wall_building

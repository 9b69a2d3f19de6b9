#include <cmath>

#include <opencv2/imgproc.hpp>

#include "wall_building/vision/depth_detectors.h"

namespace wall_building
{
namespace vision
{
void detectDepthBricks(const ReducedGeometry& geo, const DepthFrame& f, const DepthBrickParams& p, uint8_t type,
                       std::vector<Detection>& out, cv::Mat* binary)
{
  if (!f.ground.valid)
    return;
  std::vector<Region> regions;
  extractRegions(f, p.above_ground, p.close_px, regions, binary, p.open_px);
  const uint8_t all[] = { TYPE_RED, TYPE_GREEN, TYPE_BLUE, TYPE_ORANGE };
  std::vector<std::vector<cv::Point2f>> runs;
  std::vector<Segment> segs;
  for (const Region& r : regions)
  {
    const double height = r.top_z - f.ground.ground_z;
    if (height < p.min_height || height > p.max_height || r.contour.size() < 4)
      continue;
    bool closed = false;
    regionRuns(geo, f, r, r.top_z, runs, closed);
    Detection d;
    d.source = SOURCE_DEPTH;
    bool found = false;
    if (closed && !runs.empty())
    {
      std::vector<cv::Point2f> hull;
      cv::convexHull(runs[0], hull);
      double best = INFINITY;
      for (uint8_t t : all)
      {
        if (type != TYPE_UNKNOWN && t != type)
          continue;
        Eigen::Vector2d c;
        double h;
        cv::Size2f sz;
        // Contour pixel centres lie half a pixel inside the outline: compare the grown rectangle.
        if (rectangleOutline(hull, brickLength(t), BRICK_WIDTH, p.size_tol, c, h, &sz))
        {
          const double err = std::abs(sz.width - brickLength(t)) + std::abs(sz.height - BRICK_WIDTH);
          if (err < best)
          {
            best = err;
            d.type = t;
            d.position = Eigen::Vector3d(c.x(), c.y(), r.top_z - 0.5 * BRICK_HEIGHT);
            d.heading = h;
            d.weight = 1.0;
            found = true;
          }
        }
      }
    }
    else if (type != TYPE_UNKNOWN)
    {
      segs.clear();
      for (const auto& run : runs)
        polySegments(run, false, p.poly_eps, p.min_line, segs);
      Eigen::Vector2d c;
      double h;
      Outline kind;
      if (partialOutline(segs, brickLength(type), BRICK_WIDTH, p.size_tol, p.perp_tol, true, c, h, kind))
      {
        d.type = type;
        d.position = Eigen::Vector3d(c.x(), c.y(), r.top_z - 0.5 * BRICK_HEIGHT);
        d.heading = h;
        d.weight = outlineWeight(kind);
        found = true;
      }
    }
    if (found)
    {
      d.length = brickLength(d.type);
      out.push_back(d);
    }
  }
}

}  // namespace vision
}  // namespace wall_building

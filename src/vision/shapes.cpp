#include "wall_building/vision/shapes.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace wall_building
{
namespace vision
{
namespace
{
Eigen::Vector2d v2(const cv::Point2f& p)
{
  return Eigen::Vector2d(p.x, p.y);
}

/// Signed distance of p from the infinite line of s (left positive).
double lineDistance(const Segment& s, const Eigen::Vector2d& p)
{
  const Eigen::Vector2d d = s.dir();
  const Eigen::Vector2d q = p - s.a;
  return d.x() * q.y() - d.y() * q.x();
}

/// Intersection of the infinite lines of a and b (false when parallel).
bool intersect(const Segment& a, const Segment& b, Eigen::Vector2d& p)
{
  const Eigen::Vector2d r = a.b - a.a, s = b.b - b.a;
  const double den = r.x() * s.y() - r.y() * s.x();
  if (std::abs(den) < 1e-12)
    return false;
  const Eigen::Vector2d q = b.a - a.a;
  const double t = (q.x() * s.y() - q.y() * s.x()) / den;
  p = a.a + t * r;
  return true;
}

double segAngle(const Segment& s)
{
  const Eigen::Vector2d d = s.b - s.a;
  return wrapHalf(std::atan2(d.y(), d.x()));
}
}  // namespace

std::vector<std::vector<int>> interiorRuns(const std::vector<uint8_t>& at_border, bool& closed)
{
  std::vector<std::vector<int>> runs;
  const int n = int(at_border.size());
  closed = false;
  int first_border = -1;
  for (int i = 0; i < n; ++i)
    if (at_border[i])
    {
      first_border = i;
      break;
    }
  if (first_border < 0)
  {
    closed = true;
    runs.emplace_back(n);
    for (int i = 0; i < n; ++i)
      runs.back()[i] = i;
    return runs;
  }
  std::vector<int> cur;
  for (int k = 1; k <= n; ++k)  // start right after a border point: runs never wrap
  {
    const int i = (first_border + k) % n;
    if (at_border[i])
    {
      if (!cur.empty())
        runs.push_back(std::move(cur));
      cur.clear();
    }
    else
      cur.push_back(i);
  }
  if (!cur.empty())
    runs.push_back(std::move(cur));
  return runs;
}

void polySegments(const std::vector<cv::Point2f>& pts, bool closed, double eps, double min_len,
                  std::vector<Segment>& out)
{
  if (pts.size() < 2)
    return;
  std::vector<cv::Point2f> raw, poly;
  cv::approxPolyDP(pts, raw, eps, closed);
  // Noisy edges break into nearly collinear pieces: drop vertices where the polygon turns less
  // than 0.2 rad.
  const size_t nr = raw.size();
  for (size_t i = 0; i < nr; ++i)
  {
    if ((!closed && (i == 0 || i + 1 == nr)) || nr < 4)
    {
      poly.push_back(raw[i]);
      continue;
    }
    const cv::Point2f a = raw[(i + nr - 1) % nr], b = raw[i], c = raw[(i + 1) % nr];
    const double t = std::abs(std::remainder(std::atan2(c.y - b.y, c.x - b.x) - std::atan2(b.y - a.y, b.x - a.x), 2 * M_PI));
    if (t >= 0.2)
      poly.push_back(b);
  }
  const size_t n = poly.size();
  const size_t m = closed ? n : n - 1;
  for (size_t i = 0; i < m; ++i)
  {
    Segment s{ v2(poly[i]), v2(poly[(i + 1) % n]) };
    if (s.length() >= min_len)
      out.push_back(s);
  }
}

bool parallelPair(const Segment& l1, const Segment& l2, const PairParams& p, ParallelPair& out)
{
  if (halfAngleDiff(segAngle(l1), segAngle(l2)) > p.max_angle)
    return false;
  const Eigen::Vector2d e[4] = { l1.a, l1.b, l2.a, l2.b };
  const double d[4] = { std::abs(lineDistance(l2, e[0])), std::abs(lineDistance(l2, e[1])),
                        std::abs(lineDistance(l1, e[2])), std::abs(lineDistance(l1, e[3])) };
  for (double x : d)
    if (x < p.min_width || x > p.max_width)
      return false;
  std::vector<cv::Point2f> pts;
  for (const auto& q : e)
    pts.emplace_back(float(q.x()), float(q.y()));
  const cv::RotatedRect r = cv::minAreaRect(pts);
  double len = r.size.width, wid = r.size.height, ang = r.angle * M_PI / 180.0;
  if (wid > len)
  {
    std::swap(len, wid);
    ang += M_PI / 2;
  }
  if (!(len < p.length_ratio * (l1.length() + l2.length())) || wid < p.min_width || wid > p.max_width)
    return false;
  out.centre = Eigen::Vector2d(r.center.x, r.center.y);
  out.heading = wrapHalf(ang);
  out.length = len;
  out.width = wid;
  return true;
}

bool orientedRectangle(const std::vector<cv::Point2f>& hull, Eigen::Vector2d& centre, double& length,
                       double& width, double& heading)
{
  if (hull.size() < 3)
    return false;
  const cv::RotatedRect r = cv::minAreaRect(hull);
  double len = r.size.width, wid = r.size.height, ang = r.angle * M_PI / 180.0;
  if (wid > len)
  {
    std::swap(len, wid);
    ang += M_PI / 2;
  }
  centre = Eigen::Vector2d(r.center.x, r.center.y);
  length = len;
  width = wid;
  heading = wrapHalf(ang);
  return true;
}

bool rectangleOutline(const std::vector<cv::Point2f>& hull, double L, double W, double tol, Eigen::Vector2d& centre,
                      double& heading, cv::Size2f* size)
{
  Eigen::Vector2d c;
  double len = 0, wid = 0, h = 0;
  if (!orientedRectangle(hull, c, len, wid, h))
    return false;
  if (size)
    *size = cv::Size2f(float(len), float(wid));
  if (std::abs(len - L) > tol || std::abs(wid - W) > tol)
    return false;
  centre = c;
  heading = h;
  return true;
}

bool partialOutline(const std::vector<Segment>& segs, double L, double W, double tol, double perp_tol,
                    bool allow_corner, Eigen::Vector2d& centre, double& heading, Outline& kind)
{
  const size_t n = segs.size();
  double best = INFINITY;
  // U: base j perpendicular to i and k, i parallel to k, distance i-k = |base| = W or L.
  for (size_t j = 0; j < n; ++j)
  {
    const double aj = segAngle(segs[j]);
    const double base = segs[j].length();
    const bool short_base = std::abs(base - W) < tol, long_base = std::abs(base - L) < tol;
    if (!short_base && !long_base)
      continue;
    for (size_t i = 0; i < n; ++i)
      for (size_t k = i + 1; k < n; ++k)
      {
        if (i == j || k == j)
          continue;
        const double ai = segAngle(segs[i]), ak = segAngle(segs[k]);
        if (std::abs(halfAngleDiff(ai, aj) - M_PI / 2) > perp_tol || std::abs(halfAngleDiff(ak, aj) - M_PI / 2) > perp_tol ||
            halfAngleDiff(ai, ak) > perp_tol)
          continue;
        const double dist = std::abs(lineDistance(segs[i], segs[k].mid()));
        if (std::abs(dist - base) > tol)
          continue;
        // Both sides must start at the base's ends and leave it on the same side.
        const Eigen::Vector2d nrm(-segs[j].dir().y(), segs[j].dir().x());
        const double si = lineDistance(segs[j], segs[i].mid()), sk = lineDistance(segs[j], segs[k].mid());
        if (si * sk <= 0)
          continue;
        const double side = si > 0 ? 1.0 : -1.0;
        const double half_other = 0.5 * (short_base ? L : W);
        // The sides may be cut by the image border, but they may not be longer than the brick.
        const double max_side = 2 * half_other + tol;
        if (segs[i].length() > max_side || segs[k].length() > max_side)
          continue;
        const double err = std::abs(dist - base) + std::abs(base - (short_base ? W : L));
        if (err < best)
        {
          best = err;
          centre = segs[j].mid() + side * half_other * nrm;
          heading = wrapHalf(short_base ? aj + M_PI / 2 : aj);
          kind = Outline::U_SHAPE;
        }
      }
  }
  if (std::isfinite(best) || !allow_corner)
    return std::isfinite(best);
  // Corner: two perpendicular segments with nearby ends.
  for (size_t i = 0; i < n; ++i)
    for (size_t k = i + 1; k < n; ++k)
    {
      if (std::abs(halfAngleDiff(segAngle(segs[i]), segAngle(segs[k])) - M_PI / 2) > perp_tol)
        continue;
      Eigen::Vector2d c;
      if (!intersect(segs[i], segs[k], c))
        continue;
      const Segment* s[2] = { &segs[i], &segs[k] };
      Eigen::Vector2d far[2];
      bool ok = true;
      for (int q = 0; q < 2; ++q)
      {
        const double da = (s[q]->a - c).norm(), db = (s[q]->b - c).norm();
        if (std::min(da, db) > tol)
          ok = false;
        far[q] = da > db ? s[q]->a : s[q]->b;
      }
      if (!ok)
        continue;
      const int lo = s[0]->length() >= s[1]->length() ? 0 : 1;
      if (s[lo]->length() < W + tol || s[lo]->length() > L + tol || s[1 - lo]->length() > W + tol)
        continue;
      const Eigen::Vector2d dl = (far[lo] - c).normalized(), dw = (far[1 - lo] - c).normalized();
      centre = c + 0.5 * L * dl + 0.5 * W * dw;
      heading = wrapHalf(std::atan2(dl.y(), dl.x()));
      kind = Outline::CORNER;
      return true;
    }
  return false;
}

}  // namespace vision
}  // namespace wall_building

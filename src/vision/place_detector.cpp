#include "wall_building/vision/place_detector.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace wall_building
{
namespace vision
{
void PlaceMask::update(const cv::Mat& reduced, double range, int frames)
{
  if (frames_ >= frames)
    return;
  if (mask_.size() != reduced.size())
    mask_ = cv::Mat(reduced.size(), CV_8UC1, cv::Scalar(255));
  cv::Mat near = (reduced > 0) & (reduced < range);
  cv::dilate(near, near, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  mask_.setTo(0, near);
  ++frames_;
}

PlaceResult detectPlace(const ReducedGeometry& geo, const DepthFrame& f, const PlaceParams& p, int layer, double length,
                        cv::Mat* binary)
{
  PlaceResult res;
  if (!f.ground.valid || length <= 0)
    return res;
  const int W = f.z.cols, H = f.z.rows;
  const float thr = float(f.ground.ground_z + p.above_ground);
  cv::Mat bin = f.z > thr;  // NaN compares false
  cv::morphologyEx(bin, bin, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.close_px, p.close_px)));
  cv::erode(bin, bin, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p.erode_px, p.erode_px)));
  if (binary)
    bin.copyTo(*binary);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  int best = -1;
  double best_area = 4;  // pixels
  for (size_t i = 0; i < contours.size(); ++i)
  {
    const double a = cv::contourArea(contours[i]);
    if (a > best_area)
    {
      best_area = a;
      best = int(i);
    }
  }
  if (best < 0)
    return res;
  cv::Mat region(H, W, CV_8UC1, cv::Scalar(0));
  cv::drawContours(region, contours, best, cv::Scalar(255), cv::FILLED);
  // The carried brick's mask can cut the channel in two: the other pieces on the line of the
  // largest one belong to the same wall (the channel's left end may lie in one of them).
  {
    std::vector<cv::Point> pts;
    cv::findNonZero(region, pts);
    cv::Vec4f line;
    cv::fitLine(pts, line, cv::DIST_L2, 0, 0.01, 0.01);
    const cv::Point2f d(line[0], line[1]), o(line[2], line[3]);
    cv::RotatedRect rr = cv::minAreaRect(contours[best]);
    const double tol = 0.5 * std::min(rr.size.width, rr.size.height) + 1.0;
    for (size_t i = 0; i < contours.size(); ++i)
    {
      if (int(i) == best || cv::contourArea(contours[i]) < 2)
        continue;
      const cv::Moments m = cv::moments(contours[i]);
      if (!(m.m00 > 0))
        continue;
      const cv::Point2f r(float(m.m10 / m.m00) - o.x, float(m.m01 / m.m00) - o.y);
      const bool on = std::abs(d.x * r.y - d.y * r.x) <= tol;
      if (on)
        cv::drawContours(region, contours, int(i), cv::Scalar(255), cv::FILLED);
    }
  }
  region &= bin;
  // World points of the region on the channel floor plane, their heights.
  double base_z = f.ground.ground_z + p.wall_height + p.layer_height * (layer - 1);
  struct Px
  {
    Eigen::Vector2d xy;
    float z;
    bool edge;
  };
  std::vector<Px> px;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
    {
      if (!region.at<uint8_t>(y, x))
        continue;
      Px q;
      if (!geo.onPlane(x, y, f.world_T_cam, base_z, q.xy))
        continue;
      q.z = f.z.at<float>(y, x);
      // At the image border or beside removed/invalid pixels the wall may continue unseen.
      q.edge = x <= 0 || x >= W - 1 || y <= 0 || y >= H - 1 || std::isnan(f.z.at<float>(y, x - 1)) ||
               std::isnan(f.z.at<float>(y, x + 1));
      mean += q.xy;
      px.push_back(q);
    }
  if (px.size() < 5)
    return res;
  mean /= double(px.size());
  // The layer base from the wall itself: the ground estimate carries the bias of the 8 x 8
  // minimum at the ground's range, the wall is nearer.  The lowest surface of the region (its
  // lower quantile) is the channel floor or, when layer 1 is full, the top of its bricks: the
  // expected height tells which.
  {
    std::vector<float> zs;
    zs.reserve(px.size());
    for (const Px& q : px)
      if (std::isfinite(q.z))
        zs.push_back(q.z);
    if (zs.size() >= 5)
    {
      const size_t k = size_t(p.floor_quantile * (zs.size() - 1));
      std::nth_element(zs.begin(), zs.begin() + k, zs.end());
      const double low = zs[k], floor1 = f.ground.ground_z + p.wall_height;
      const int low_layer = std::abs(low - (floor1 + p.layer_height)) < std::abs(low - floor1) ? 2 : 1;
      base_z = low + p.layer_height * (layer - low_layer);
    }
  }
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Px& q : px)
    cov += (q.xy - mean) * (q.xy - mean).transpose();
  double axis = 0.5 * std::atan2(2 * cov(0, 1), cov(0, 0) - cov(1, 1));
  Eigen::Vector2d u(std::cos(axis), std::sin(axis));
  // Point the axis to the image's right (the camera's +x seen in the world).
  const Eigen::Vector2d cam_x = f.world_T_cam.linear().col(0).head<2>();
  if (u.dot(cam_x) < 0)
  {
    u = -u;
    axis += M_PI;
  }
  res.wall = true;
  res.heading = wrapPi(axis);
  double s_min = INFINITY, s_max = -INFINITY;
  bool left_edge = false;
  for (const Px& q : px)
  {
    const double s = u.dot(q.xy - mean);
    if (s < s_min)
    {
      s_min = s;
      left_edge = q.edge;
    }
    s_max = std::max(s_max, s);
  }
  // The erosion shortened the region by erode_px / 2 reduced pixels at each end.
  // Footprint of one reduced pixel at the channel [m].
  const double pix = std::max(0.1, f.world_T_cam.translation().z() - base_z) * (geo.ray(1, 0) - geo.ray(0, 0)).x();
  const double grow = 0.5 * (p.erode_px - 1) * pix;
  s_min -= grow;
  s_max += grow;
  res.left_end_visible = !left_edge;
  res.left_end.head<2>() = mean + s_min * u;
  res.left_end.z() = base_z;
  // Bins along the channel: free (surface at the layer base) or occupied (a brick on it).
  const int nb = std::max(1, int(std::ceil((s_max - s_min) / p.bin)));
  std::vector<int> nfree(nb, 0), nocc(nb, 0);
  for (const Px& q : px)
  {
    const int b = std::min(nb - 1, std::max(0, int((u.dot(q.xy - mean) - s_min) / p.bin)));
    if (q.z > base_z + p.occupied_margin)
      ++nocc[b];
    else
      ++nfree[b];
  }
  // The spot starts after the last occupied bin of the leftmost run of bricks (or at the end).
  double start = s_min;
  const double need = length + p.end_gap;
  int run = 0;
  for (int b = 0; b < nb; ++b)
  {
    if (nocc[b] > nfree[b])
    {
      run = 0;
      start = s_min + (b + 1) * p.bin;
      continue;
    }
    ++run;
    if (run * p.bin >= need)
    {
      res.spot = true;
      break;
    }
  }
  if (!res.spot)
    return res;
  const double s = start + p.end_gap + 0.5 * length;
  res.position.head<2>() = mean + s * u;
  res.position.z() = base_z;
  return res;
}

}  // namespace vision
}  // namespace wall_building

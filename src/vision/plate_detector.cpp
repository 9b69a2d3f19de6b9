#include "wall_building/vision/plate_detector.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "wall_building/vision/shapes.h"

namespace wall_building
{
namespace vision
{
namespace
{
double plateLength(uint8_t type)
{
  return type == TYPE_RED ? 0.20 : type == TYPE_ORANGE ? 0.19 : type == TYPE_UNKNOWN ? 0.0 : 0.30;
}
}  // namespace

PlateDetector::PlateDetector(const render::OcamModel& model, const PlateParams& p) : model_(model), p_(p)
{
  const int W = model_.params().width, H = model_.params().height;
  in_lens_.assign(size_t(W) * H, 0);
  const double lim = model_.maxAngle() - 0.03;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c)
      in_lens_[size_t(r) * W + c] = model_.offAxisAngle(r, c) < lim;
}

uint8_t PlateDetector::sampleType(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector3d& p)
{
  double row, col;
  if (!model_.rayToPixel(cam_T_world * p, row, col))
    return TYPE_UNKNOWN;
  const int r = int(std::lround(row)), c = int(std::lround(col));
  if (r < 0 || c < 0 || r >= bgr.rows || c >= bgr.cols)
    return TYPE_UNKNOWN;
  return classifyPixel(p_.colours, bgr.ptr<uint8_t>(r) + 3 * c);
}

void PlateDetector::colourAround(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Eigen::Vector2d& c,
                                 double heading, double z, int counts[5], int far[5][2])
{
  std::fill(counts, counts + 5, 0);
  for (int t = 0; t < 5; ++t)
    far[t][0] = far[t][1] = 0;
  const Eigen::Vector2d u(std::cos(heading), std::sin(heading)), v(-u.y(), u.x());
  const int n = std::max(1, int(std::floor(p_.colour_radius / p_.colour_step)));
  const double half_w = 0.5 * BRICK_WIDTH;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
    {
      const double a = i * p_.colour_step, b = j * p_.colour_step;
      const Eigen::Vector2d off = a * u + b * v;
      const uint8_t t = sampleType(bgr, cam_T_world, Eigen::Vector3d(c.x() + off.x(), c.y() + off.y(), z));
      if (t < TYPE_RED || t > TYPE_ORANGE)
        continue;
      ++counts[t];
      // Beyond half the brick width along one axis and within it along the other: only the
      // brick's long axis has colour there.
      if (std::abs(a) > half_w + 0.01 && std::abs(b) < half_w)
        ++far[t][0];
      if (std::abs(b) > half_w + 0.01 && std::abs(a) < half_w)
        ++far[t][1];
    }
}

void PlateDetector::orientPlate(Plate& q, const int far[5][2]) const
{
  // Nearly square plates (RED 0.20 x 0.15): the brick's colour decides which axis is its length.
  if (q.outline != Outline::WHOLE || q.length >= 1.6 * q.width)
    return;
  if (far[q.colour][1] > far[q.colour][0])
    q.heading = wrapHalf(q.heading + M_PI / 2);
  q.axis_known = far[q.colour][1] != far[q.colour][0];
}

int PlateDetector::typeAround(const cv::Mat& bgr, const Eigen::Isometry3d& cam_T_world, const Plate& pl, double top_z,
                              int counts[5], int far[5][2])
{
  colourAround(bgr, cam_T_world, pl.centre, pl.heading, top_z, counts, far);
  int best = 0;
  for (int t = 1; t <= 4; ++t)
    if (counts[t] > counts[best])
      best = t;
  return best == 0 || counts[best] < p_.min_colour_samples ? int(TYPE_UNKNOWN) : best;
}

bool PlateDetector::findPlate(const std::vector<cv::Point>& contour, const Eigen::Isometry3d& T, double plane_z,
                              bool low, Plate& out)
{
  const int W = model_.params().width, b = p_.border_px;
  std::vector<uint8_t> border(contour.size(), 0);
  std::vector<cv::Point2f> world(contour.size());
  const Eigen::Matrix3d& R = T.linear();
  const double cz = T.translation().z();
  bool any_border = false;
  for (size_t i = 0; i < contour.size(); ++i)
  {
    const cv::Point q = contour[i];
    bool at = q.x <= roi_.x + b || q.y <= roi_.y + b || q.x >= roi_.x + roi_.width - 1 - b ||
              q.y >= roi_.y + roi_.height - 1 - b || !in_lens_[size_t(q.y) * W + q.x];
    // One step: undistort (OCam cam2world) and rotate to the world, then meet the plate plane.
    const Eigen::Vector3d w = R * model_.pixelToRay(q.y, q.x);
    if (w.z() > -1e-3)
      at = true;
    else
    {
      const double t = (plane_z - cz) / w.z();
      world[i] = cv::Point2f(float(T.translation().x() + t * w.x()), float(T.translation().y() + t * w.y()));
    }
    border[i] = at;
    any_border |= at;
  }
  if (!any_border)
  {
    std::vector<cv::Point2f> hull;
    cv::convexHull(world, hull);
    Eigen::Vector2d c;
    double len = 0, wid = 0, heading = 0;
    if (!orientedRectangle(hull, c, len, wid, heading))
      return false;
    if (len < p_.min_length || len > p_.max_length || wid < p_.min_width || wid > p_.max_width)
      return false;
    out.centre = c;
    out.heading = heading;
    out.length = len;
    out.width = wid;
    out.outline = Outline::WHOLE;
    return true;
  }
  if (!low || plate_len_ <= 0)
    return false;
  bool closed = false;
  std::vector<Segment> segs;
  for (const auto& idx : interiorRuns(border, closed))
  {
    std::vector<cv::Point2f> pts;
    for (int i : idx)
      pts.push_back(world[i]);
    polySegments(pts, false, 0.012, 0.03, segs);
  }
  Outline kind;
  if (!partialOutline(segs, plate_len_, p_.plate_width, p_.u_tol, p_.perp_tol, false, out.centre, out.heading, kind))
    return false;
  out.outline = kind;
  out.length = out.width = 0;
  return true;
}

void PlateDetector::detect(const cv::Mat& bgr, const Eigen::Isometry3d& T, double ground_z, uint8_t wanted,
                           std::vector<Detection>& out, std::vector<Plate>* plates_out, const cv::Rect* roi)
{
  // Only the region of interest (a tracked brick) is segmented; what it cuts counts as cut by
  // the image border.
  roi_ = cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi)
    roi_ &= *roi;
  if (roi_.area() == 0)
    return;
  mask_.create(bgr.size(), CV_8UC1);
  if (roi_.area() < bgr.cols * bgr.rows)
    mask_.setTo(0);
  cv::Mat sub = mask_(roi_);
  whiteMask(bgr(roi_), p_.colours.white, sub);
  if (p_.close_px > 1)
  {
    if (kernel_.rows != p_.close_px)
      kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(p_.close_px, p_.close_px));
    cv::morphologyEx(sub, sub, cv::MORPH_CLOSE, kernel_);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(sub, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, roi_.tl());
  const double plane_z = ground_z + p_.plate_height, top_z = ground_z + BRICK_HEIGHT;
  const double h = T.translation().z() - plane_z;
  if (!(h > 0.05))
    return;
  const bool low = h < p_.u_max_height;
  plate_len_ = plateLength(wanted);
  const Eigen::Isometry3d cam_T_world = T.inverse();
  std::vector<Plate> plates;
  // Pass 1: every plate on the layer-1 plane with its type (the layer test of pass 2 must know the
  // other bricks' tops: their colour is not a side face).
  struct Candidate
  {
    size_t contour;
    Plate plate;
    int far[5][2];
  };
  std::vector<Candidate> cands;
  std::vector<Plate> typed;
  for (size_t i = 0; i < contours.size(); ++i)
  {
    const cv::Rect bb = cv::boundingRect(contours[i]);
    if (bb.area() < p_.min_area_px)
      continue;
    Candidate cd;
    cd.contour = i;
    if (!findPlate(contours[i], T, plane_z, low, cd.plate))
      continue;
    int counts[5];
    const int best = typeAround(bgr, cam_T_world, cd.plate, top_z, counts, cd.far);
    if (best == TYPE_UNKNOWN)
      continue;
    cd.plate.colour = uint8_t(best);
    orientPlate(cd.plate, cd.far);
    cands.push_back(cd);
    typed.push_back(cd.plate);
  }
  // Pass 2: plates on taller stacks (UGV pillars): the layer from the silhouette of the stack's
  // side faces (src/vision/plate_layer.cpp), then the plate and its colour again on that plane.
  // ORANGE: with the brick's layout (plate_orange.cpp).  Grasping, a height not observable stays
  // on Alg. 2's plane (the tracked brick is near the nadir).
  others_ = &typed;
  for (size_t i = 0; i < cands.size(); ++i)
  {
    Plate pl = cands[i].plate;
    const int best = pl.colour;
    if (best != TYPE_ORANGE && p_.height.enabled)
    {
      self_ = pl.centre;
      int layer = layerFromSilhouette(bgr, cam_T_world, T.translation(), pl, uint8_t(best), plane_z, 0.0,
                                      0.5 * brickLength(uint8_t(best)));
      if (layer == 0 && wanted != TYPE_UNKNOWN)
        layer = 1;
      if (layer == 0)
      {
        // Height not observable: kept as a plate of its type (the ORANGE layout must not take
        // it for a partner), not reported.
        pl.layer = 0;
        plates.push_back(pl);
        continue;
      }
      if (layer > 1)
      {
        const double lift = BRICK_HEIGHT * (layer - 1);
        Plate hi;
        hi.layer = layer;
        if (!findPlate(contours[cands[i].contour], T, plane_z + lift, low, hi))
          continue;
        int counts[5], far[5][2];
        const int t = typeAround(bgr, cam_T_world, hi, top_z + lift, counts, far);
        if (t == TYPE_UNKNOWN)
          continue;
        hi.colour = uint8_t(t);
        orientPlate(hi, far);
        pl = hi;
      }
    }
    plates.push_back(pl);
  }
  for (const Plate& pl : plates)
  {
    if (pl.layer == 0 || pl.colour == TYPE_ORANGE || (wanted != TYPE_UNKNOWN && pl.colour != wanted))
      continue;
    Detection d;
    d.type = pl.colour;
    d.position = Eigen::Vector3d(pl.centre.x(), pl.centre.y(), ground_z + (pl.layer - 0.5) * BRICK_HEIGHT);
    d.heading = pl.heading;
    d.length = brickLength(pl.colour);
    d.weight = outlineWeight(pl.outline);
    d.source = SOURCE_COLOUR;
    out.push_back(d);
  }
  if (wanted == TYPE_UNKNOWN || wanted == TYPE_ORANGE)
    orangeBricks(bgr, cam_T_world, T.translation(), plates, ground_z, wanted == TYPE_ORANGE, out);
  others_ = nullptr;
  if (plates_out)
    *plates_out = std::move(plates);
}

bool PlateDetector::regionOf(const Eigen::Isometry3d& world_T_cam, const Eigen::Vector3d& c, double half, cv::Rect& roi) const
{
  const Eigen::Isometry3d cam_T_world = world_T_cam.inverse();
  double r0 = INFINITY, r1 = -INFINITY, c0 = INFINITY, c1 = -INFINITY;
  // The square's outline every quarter side (the fish-eye bends straight edges).
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
    {
      if (std::abs(i) != 2 && std::abs(j) != 2)
        continue;
      double row, col;
      if (!model_.rayToPixel(cam_T_world * (c + Eigen::Vector3d(0.5 * i * half, 0.5 * j * half, 0)), row, col))
        return false;
      r0 = std::min(r0, row);
      r1 = std::max(r1, row);
      c0 = std::min(c0, col);
      c1 = std::max(c1, col);
    }
  roi = cv::Rect(cv::Point(int(std::floor(c0)) - 2, int(std::floor(r0)) - 2), cv::Point(int(std::ceil(c1)) + 3, int(std::ceil(r1)) + 3));
  return true;
}

}  // namespace vision
}  // namespace wall_building

#include "wall_building/render/fisheye_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wall_building
{
namespace render
{
namespace
{
constexpr float INF = std::numeric_limits<float>::infinity();
constexpr size_t NOISE_TABLE = size_t(1) << 21;
constexpr double DEG = M_PI / 180.0;

inline uint8_t sat(float v)
{
  return v <= 0.0f ? 0 : (v >= 255.0f ? 255 : static_cast<uint8_t>(v + 0.5f));
}

bool validColour(const Colour& c)
{
  return c.b >= 0 && c.b <= 255 && c.g >= 0 && c.g <= 255 && c.r >= 0 && c.r <= 255;
}
}  // namespace

void FisheyeParams::validate() const
{
  auto bad = [](const std::string& what) { throw std::invalid_argument("fisheye: " + what); };
  if (!validColour(sky))
    bad("sky colour channels must be in [0, 255]");
  ground.validate();
  if (!(sun_dir.allFinite() && sun_dir.norm() > 1e-6 && sun_dir.z() > 0))
    bad("sun_dir must be a finite vector pointing up (z > 0)");
  if (!(ambient >= 0 && ambient <= 1))
    bad("ambient must be in [0, 1]");
  if (!(wing_alpha >= 0 && wing_alpha <= 1))
    bad("wing_alpha must be in [0, 1]");
  if (!(noise_sigma >= 0 && noise_sigma <= 40))
    bad("noise_sigma must be in [0, 40] grey levels");
  if (!(brightness > 0 && brightness <= 4))
    bad("brightness must be in (0, 4]");
}

FisheyeRenderer::FisheyeRenderer(const OcamModel& model, const FisheyeParams& p, uint64_t seed)
  : model_(model), p_(p), texture_(p.ground, seed ^ 0x5a17d5a17dULL), rng_(seed)
{
  p_.validate();
  w_ = model_.params().width;
  h_ = model_.params().height;
  const size_t n = size_t(w_) * h_;
  rx_.resize(n);
  ry_.resize(n);
  rz_.resize(n);
  mask_.resize(n);
  tbuf_.resize(n);
  for (int r = 0; r < h_; ++r)
    for (int c = 0; c < w_; ++c)
    {
      const size_t i = size_t(r) * w_ + c;
      const Eigen::Vector3d ray = model_.pixelToRay(r, c);
      rx_[i] = static_cast<float>(ray.x());
      ry_[i] = static_cast<float>(ray.y());
      rz_[i] = static_cast<float>(ray.z());
      mask_[i] = std::atan2(ray.head<2>().norm(), ray.z()) <= model_.maxAngle();
    }
  noise_.resize(NOISE_TABLE);
  std::normal_distribution<double> gauss(0.0, p_.noise_sigma);
  for (int8_t& v : noise_)
    v = static_cast<int8_t>(std::max(-127.0, std::min(127.0, std::round(gauss(rng_)))));
  sun_ = p_.sun_dir.normalized();
  shade_norm_ = static_cast<float>(1.0 / (p_.ambient + (1.0 - p_.ambient) * sun_.z()));
}

float FisheyeRenderer::shade(const Eigen::Vector3d& n) const
{
  return static_cast<float>((p_.ambient + (1.0 - p_.ambient) * std::max(0.0, n.dot(sun_))) * shade_norm_);
}

void FisheyeRenderer::render(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& bgr)
{
  if (bgr.type() != CV_8UC3 || bgr.rows != h_ || bgr.cols != w_)
    throw std::invalid_argument("fisheye: output must be CV_8UC3 of the model's image size");
  drawBackground(scene, world_T_cam, bgr);
  const Eigen::Isometry3d cam_T_world = world_T_cam.inverse();
  cv::Rect rect;
  for (const bool transparent : { false, true })
    for (const Box& box : scene.boxes)
      if ((box.material == Material::TRANSPARENT) == transparent && boxRect(box, cam_T_world, rect))
        drawBox(box, cam_T_world, rect, bgr, transparent);
  // Exposure and sensor noise; black beyond the lens circle.
  const float gain = static_cast<float>(p_.brightness);
  const bool noisy = p_.noise_sigma > 0;
  const size_t need = size_t(3) * w_ * h_;
  const size_t off = need < NOISE_TABLE ? std::uniform_int_distribution<size_t>(0, NOISE_TABLE - need)(rng_) : 0;
  const int8_t* nz = noise_.data() + off;
  for (int r = 0; r < h_; ++r)
  {
    uint8_t* px = bgr.ptr<uint8_t>(r);
    const uint8_t* m = &mask_[size_t(r) * w_];
    for (int c = 0; c < w_; ++c, px += 3)
    {
      if (!m[c])
      {
        px[0] = px[1] = px[2] = 0;
        continue;
      }
      const size_t k = noisy && need <= NOISE_TABLE ? 3 * (size_t(r) * w_ + c) : 0;
      for (int ch = 0; ch < 3; ++ch)
        px[ch] = sat(gain * px[ch] + (noisy ? nz[k + ch] : 0));
    }
  }
}

void FisheyeRenderer::drawBackground(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& bgr)
{
  const Eigen::Matrix3f R = world_T_cam.linear().cast<float>();
  const Eigen::Vector3d o = world_T_cam.translation();
  const bool ground = scene.ground && o.z() > 0;
  const uint8_t sky[3] = { sat(p_.sky.b), sat(p_.sky.g), sat(p_.sky.r) };
  const Colour& sand = texture_.sand();
  const double pixel_angle = 1.0 / std::abs(model_.params().pol[0]);  // [rad] near the centre
  for (int r = 0; r < h_; ++r)
  {
    uint8_t* px = bgr.ptr<uint8_t>(r);
    for (int c = 0; c < w_; ++c, px += 3)
    {
      const size_t i = size_t(r) * w_ + c;
      tbuf_[i] = INF;
      if (!mask_[i])
        continue;
      const float dz = R(2, 0) * rx_[i] + R(2, 1) * ry_[i] + R(2, 2) * rz_[i];
      if (!ground || dz > -1e-6f)
      {
        px[0] = sky[0];
        px[1] = sky[1];
        px[2] = sky[2];
        continue;
      }
      const float dx = R(0, 0) * rx_[i] + R(0, 1) * ry_[i] + R(0, 2) * rz_[i];
      const float dy = R(1, 0) * rx_[i] + R(1, 1) * ry_[i] + R(1, 2) * rz_[i];
      const double t = -o.z() / dz;
      const double x = o.x() + t * dx, y = o.y() + t * dy;
      tbuf_[i] = static_cast<float>(t);
      const GroundMarking* mark = nullptr;
      for (const GroundMarking& m : scene.markings)
      {
        const double ex = x - m.centre.x(), ey = y - m.centre.y();
        if (std::abs(ex * m.axis.x() + ey * m.axis.y()) <= m.half.x() &&
            std::abs(-ex * m.axis.y() + ey * m.axis.x()) <= m.half.y())
        {
          mark = &m;
          break;
        }
      }
      if (mark)
      {
        px[0] = sat(mark->colour.b);
        px[1] = sat(mark->colour.g);
        px[2] = sat(mark->colour.r);
        continue;
      }
      const float f = texture_.factor(x, y, t * pixel_angle / std::max(0.2f, -dz));
      px[0] = sat(sand.b * f);
      px[1] = sat(sand.g * f);
      px[2] = sat(sand.r * f);
    }
  }
}

bool FisheyeRenderer::boxRect(const Box& box, const Eigen::Isometry3d& cam_T_world, cv::Rect& rect) const
{
  const cv::Rect full(0, 0, w_, h_);
  if (exhaustive_)
  {
    rect = full;
    return true;
  }
  const Eigen::Vector3d c = cam_T_world * box.centre;
  const Eigen::Matrix3d R = cam_T_world.linear() * box.rotation;
  // Camera inside (or touching) the box, or the box covers the backward axis: every pixel may see it.
  const Eigen::Vector3d local = R.transpose() * (-c);
  if ((local.array().abs() <= box.half.array() + 0.01).all())
  {
    rect = full;
    return true;
  }
  {
    const Eigen::Vector3d d = R.transpose() * Eigen::Vector3d(0, 0, -1);
    double tn = -INFINITY, tf = INFINITY;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a)
    {
      if (std::abs(d(a)) < 1e-12)
        miss = std::abs(local(a)) > box.half(a);
      else
      {
        double t1 = (-box.half(a) - local(a)) / d(a), t2 = (box.half(a) - local(a)) / d(a);
        if (t1 > t2)
          std::swap(t1, t2);
        tn = std::max(tn, t1);
        tf = std::min(tf, t2);
      }
    }
    if (!miss && tn <= tf && tf > 0)
    {
      rect = full;
      return true;
    }
  }
  Eigen::Vector3d corner[8];
  for (int k = 0; k < 8; ++k)
    corner[k] = c + R * Eigen::Vector3d((k & 1 ? 1 : -1) * box.half.x(), (k & 2 ? 1 : -1) * box.half.y(),
                                        (k & 4 ? 1 : -1) * box.half.z());
  const double amax = model_.maxAngle();
  const double aclamp = amax + 1.0 * DEG;
  double rmin = INFINITY, rmax = -INFINITY, cmin = INFINITY, cmax = -INFINITY;
  bool any_in = false;
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1)
    {
      if (a & bit)
        continue;  // each edge once: from the corner with the bit clear
      const Eigen::Vector3d& pa = corner[a];
      const Eigen::Vector3d& pb = corner[a | bit];
      const double ang = std::acos(std::max(-1.0, std::min(1.0, pa.normalized().dot(pb.normalized()))));
      const int n = std::max(1, std::min(256, static_cast<int>(std::ceil(ang / (2.0 * DEG)))));
      for (int k = (a == 0 && bit == 1 ? 0 : 1); k <= n; ++k)
      {
        Eigen::Vector3d p = pa + (pb - pa) * (double(k) / n);
        const double rho = p.head<2>().norm();
        const double angle = std::atan2(rho, p.z());
        if (angle > 175.0 * DEG)
        {
          rect = full;
          return true;
        }
        any_in = any_in || angle <= amax;
        if (angle > aclamp)
          p = Eigen::Vector3d(p.x() / rho * std::sin(aclamp), p.y() / rho * std::sin(aclamp), std::cos(aclamp));
        double row, col;
        if (!model_.project(p, row, col))
          continue;
        rmin = std::min(rmin, row);
        rmax = std::max(rmax, row);
        cmin = std::min(cmin, col);
        cmax = std::max(cmax, col);
      }
    }
  // Corner 0 is the k = 0 sample of edge (0, 1); every other corner ends an edge (k = n).
  if (!any_in)
    return false;
  const int margin = 2;
  const int c0 = std::max(0, static_cast<int>(std::floor(cmin)) - margin);
  const int c1 = std::min(w_ - 1, static_cast<int>(std::ceil(cmax)) + margin);
  const int r0 = std::max(0, static_cast<int>(std::floor(rmin)) - margin);
  const int r1 = std::min(h_ - 1, static_cast<int>(std::ceil(rmax)) + margin);
  if (c0 > c1 || r0 > r1)
    return false;
  rect = cv::Rect(c0, r0, c1 - c0 + 1, r1 - r0 + 1);
  return true;
}

void FisheyeRenderer::drawBox(const Box& box, const Eigen::Isometry3d& cam_T_world, const cv::Rect& rect,
                              cv::Mat& bgr, bool transparent)
{
  // Ray in the box frame: origin o + t M ray.
  const Eigen::Matrix3f M = (box.rotation.transpose() * cam_T_world.linear().transpose()).cast<float>();
  const Eigen::Vector3d od = box.rotation.transpose() * (cam_T_world.inverse().translation() - box.centre);
  const float lo[3] = { float(-box.half.x() - od.x()), float(-box.half.y() - od.y()), float(-box.half.z() - od.z()) };
  const float hi[3] = { float(box.half.x() - od.x()), float(box.half.y() - od.y()), float(box.half.z() - od.z()) };
  // Face f = 2 axis + (negative side ? 1 : 0): outside colour, and a dark inside colour.
  float face[12][3];
  for (int f = 0; f < 6; ++f)
  {
    const Eigen::Vector3d n = (f & 1 ? -1.0 : 1.0) * box.rotation.col(f / 2);
    const float s = transparent ? 1.0f : shade(n);
    const float cols[3] = { box.colour.b, box.colour.g, box.colour.r };
    for (int ch = 0; ch < 3; ++ch)
    {
      face[f][ch] = std::min(255.0f, cols[ch] * s);
      face[6 + f][ch] = 0.35f * cols[ch];
    }
  }
  const float alpha = static_cast<float>(p_.wing_alpha);
  for (int r = rect.y; r < rect.y + rect.height; ++r)
  {
    uint8_t* row = bgr.ptr<uint8_t>(r);
    for (int c = rect.x; c < rect.x + rect.width; ++c)
    {
      const size_t i = size_t(r) * w_ + c;
      if (!mask_[i])
        continue;
      const float d[3] = { M(0, 0) * rx_[i] + M(0, 1) * ry_[i] + M(0, 2) * rz_[i],
                           M(1, 0) * rx_[i] + M(1, 1) * ry_[i] + M(1, 2) * rz_[i],
                           M(2, 0) * rx_[i] + M(2, 1) * ry_[i] + M(2, 2) * rz_[i] };
      float tn = -INF, tf = INF;
      int fn = 0, ff = 0;
      bool miss = false;
      for (int a = 0; a < 3; ++a)
      {
        if (d[a] == 0.0f)
        {
          if (lo[a] > 0 || hi[a] < 0)
          {
            miss = true;
            break;
          }
          continue;
        }
        const float inv = 1.0f / d[a];
        const float t1 = lo[a] * inv, t2 = hi[a] * inv;  // -side and +side planes
        const bool pos = d[a] > 0;                       // enters through the -side
        const float te = pos ? t1 : t2, tx = pos ? t2 : t1;
        if (te > tn)
        {
          tn = te;
          fn = 2 * a + (pos ? 1 : 0);
        }
        if (tx < tf)
        {
          tf = tx;
          ff = 2 * a + (pos ? 0 : 1);
        }
      }
      if (miss || tn > tf || tf <= 0)
        continue;
      const bool inside = tn <= 0;
      const float t = inside ? tf : tn;
      if (t >= tbuf_[i])
        continue;
      uint8_t* px = row + 3 * c;
      if (transparent)
      {
        for (int ch = 0; ch < 3; ++ch)
          px[ch] = sat((1 - alpha) * px[ch] + alpha * face[fn][ch]);
        continue;
      }
      tbuf_[i] = t;
      const float* col = inside ? face[6 + ff] : face[fn];
      px[0] = sat(col[0]);
      px[1] = sat(col[1]);
      px[2] = sat(col[2]);
    }
  }
}

}  // namespace render
}  // namespace wall_building

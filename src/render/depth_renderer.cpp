#include "wall_building/render/depth_renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wall_building
{
namespace render
{
void PinholeIntrinsics::validate() const
{
  auto bad = [](const std::string& what) { throw std::invalid_argument("pinhole intrinsics: " + what); };
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    bad("width, height must be in [1, 8192]");
  if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy)))
    bad("fx, fy must be > 0");
  if (!(std::isfinite(cx) && std::isfinite(cy)))
    bad("cx, cy must be finite");
}

PinholeDepthRenderer::PinholeDepthRenderer(const PinholeIntrinsics& k, double near, double far)
  : k_(k), near_(near), far_(far)
{
  k_.validate();
  if (!(near > 0 && far > near))
    throw std::invalid_argument("depth renderer: need 0 < near < far");
  side_normals_[0] = Eigen::Vector3d(1, 0, k_.cx / k_.fx).normalized();
  side_normals_[1] = Eigen::Vector3d(-1, 0, (k_.width - k_.cx) / k_.fx).normalized();
  side_normals_[2] = Eigen::Vector3d(0, 1, k_.cy / k_.fy).normalized();
  side_normals_[3] = Eigen::Vector3d(0, -1, (k_.height - k_.cy) / k_.fy).normalized();
}

void PinholeDepthRenderer::render(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& inv_depth,
                                  const std::vector<uint8_t>* skip) const
{
  inv_depth.create(k_.height, k_.width, CV_32FC1);
  inv_depth.setTo(0.0f);
  if (!world_T_cam.matrix().allFinite())
    return;  // nothing is seen from nowhere
  const Eigen::Isometry3d cam_T_world = world_T_cam.inverse();
  if (scene.ground && world_T_cam.translation().z() > 0)
    drawGround(cam_T_world, world_T_cam.translation().z(), inv_depth);
  for (size_t i = 0; i < scene.boxes.size(); ++i)
    if (!(skip && i < skip->size() && (*skip)[i]))
      drawBox(scene.boxes[i], cam_T_world, inv_depth);
}

void PinholeDepthRenderer::drawGround(const Eigen::Isometry3d& cam_T_world, double cam_height, cv::Mat& buf) const
{
  // Plane z_world = 0 in the camera frame: n . X = k with n = R_cw e_z, k = -height.
  const Eigen::Vector3d n = cam_T_world.linear().col(2);
  const double k = -cam_height;
  const float A = static_cast<float>(n.x() / (k_.fx * k));
  const float B = static_cast<float>(n.y() / (k_.fy * k));
  const float C = static_cast<float>((n.z() - n.x() * k_.cx / k_.fx - n.y() * k_.cy / k_.fy) / k);
  for (int v = 0; v < k_.height; ++v)
  {
    float* row = buf.ptr<float>(v);
    const float base = B * v + C;
    for (int u = 0; u < k_.width; ++u)
    {
      const float iz = A * u + base;
      row[u] = iz > 1e-4f ? iz : 0.0f;  // nearer than 10 km: no glitter along the horizon
    }
  }
}

void PinholeDepthRenderer::drawBox(const Box& box, const Eigen::Isometry3d& cam_T_world, cv::Mat& buf) const
{
  if (!box.centre.allFinite() || !box.rotation.allFinite() || !box.half.allFinite())
    return;
  const Eigen::Vector3d c = cam_T_world * box.centre;
  const double radius = box.half.norm();
  if (c.z() + radius < near_ || c.z() - radius > far_)
    return;
  for (const auto& sn : side_normals_)
    if (sn.dot(c) < -radius)
      return;
  const Eigen::Matrix3d R = cam_T_world.linear() * box.rotation;
  const Eigen::Vector3d ax[3] = { R.col(0) * box.half.x(), R.col(1) * box.half.y(), R.col(2) * box.half.z() };
  // Camera inside the box: draw the inside of its faces instead of the outside.
  const Eigen::Vector3d local = R.transpose() * (-c);
  const bool inside = (local.array().abs() <= box.half.array()).all();
  for (int i = 0; i < 3; ++i)
  {
    const int j = (i + 1) % 3, l = (i + 2) % 3;
    for (const double s : { 1.0, -1.0 })
    {
      const Eigen::Vector3d n = s * R.col(i);
      const Eigen::Vector3d p = c + s * ax[i];
      const double k = n.dot(p);  // plane n . X = k; the camera (origin) is on its outer side iff k < 0
      if ((inside ? k : -k) <= 1e-9)
        continue;
      const Eigen::Vector3d quad[4] = { p + ax[j] + ax[l], p - ax[j] + ax[l], p - ax[j] - ax[l], p + ax[j] - ax[l] };
      // Sutherland-Hodgman against z >= near.
      Eigen::Vector3d poly[8];
      int m = 0;
      for (int q = 0; q < 4; ++q)
      {
        const Eigen::Vector3d& a = quad[q];
        const Eigen::Vector3d& b = quad[(q + 1) % 4];
        const bool ina = a.z() >= near_, inb = b.z() >= near_;
        if (ina)
          poly[m++] = a;
        if (ina != inb)
          poly[m++] = a + (b - a) * ((near_ - a.z()) / (b.z() - a.z()));
      }
      if (m >= 3)
        drawPolygon(poly, m, n, k, buf);
    }
  }
}

void PinholeDepthRenderer::drawPolygon(const Eigen::Vector3d* poly, int n, const Eigen::Vector3d& normal, double k,
                                       cv::Mat& buf) const
{
  double pu[8], pv[8];
  double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
  for (int i = 0; i < n; ++i)
  {
    const double iz = 1.0 / poly[i].z();
    pu[i] = k_.fx * poly[i].x() * iz + k_.cx;
    pv[i] = k_.fy * poly[i].y() * iz + k_.cy;
    umin = std::min(umin, pu[i]);
    umax = std::max(umax, pu[i]);
    vmin = std::min(vmin, pv[i]);
    vmax = std::max(vmax, pv[i]);
  }
  const int u0 = std::max(0, static_cast<int>(std::ceil(umin - 1e-6)));
  const int u1 = std::min(k_.width - 1, static_cast<int>(std::floor(umax + 1e-6)));
  const int v0 = std::max(0, static_cast<int>(std::ceil(vmin - 1e-6)));
  const int v1 = std::min(k_.height - 1, static_cast<int>(std::floor(vmax + 1e-6)));
  if (u0 > u1 || v0 > v1)
    return;
  double area = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const int j = (i + 1) % n;
    area += pu[i] * pv[j] - pu[j] * pv[i];
  }
  if (std::abs(area) < 1e-12)
    return;
  const double orient = area > 0 ? 1.0 : -1.0;
  // Edge i: E(u, v) = orient * ((u_j - u_i)(v - v_i) - (v_j - v_i)(u - u_i)) >= 0 inside,
  // i.e. a_i u + b_i(v) >= 0 with a_i = -orient (v_j - v_i).
  double ea[8], eb0[8], ebv[8];
  for (int i = 0; i < n; ++i)
  {
    const int j = (i + 1) % n;
    const double du = pu[j] - pu[i], dv = pv[j] - pv[i];
    ea[i] = -orient * dv;
    ebv[i] = orient * du;
    eb0[i] = orient * (-du * pv[i] + dv * pu[i]);
  }
  // 1/z over the image: (n . ray(u, v)) / k.
  const double A = normal.x() / (k_.fx * k), B = normal.y() / (k_.fy * k);
  const double C = (normal.z() - normal.x() * k_.cx / k_.fx - normal.y() * k_.cy / k_.fy) / k;
  const double eps = 1e-7 * (umax - umin + vmax - vmin + 1.0);
  for (int v = v0; v <= v1; ++v)
  {
    double lo = u0, hi = u1;
    bool empty = false;
    for (int i = 0; i < n && !empty; ++i)
    {
      const double b = eb0[i] + ebv[i] * v + eps;
      if (ea[i] > 1e-12)
        lo = std::max(lo, -b / ea[i]);
      else if (ea[i] < -1e-12)
        hi = std::min(hi, -b / ea[i]);
      else if (b < 0)
        empty = true;
    }
    if (empty)
      continue;
    const int a = std::max(u0, static_cast<int>(std::ceil(lo)));
    const int z = std::min(u1, static_cast<int>(std::floor(hi)));
    if (a > z)
      continue;
    float* row = buf.ptr<float>(v);
    const float fa = static_cast<float>(A), base = static_cast<float>(B * v + C);
    for (int u = a; u <= z; ++u)
    {
      const float iz = fa * u + base;
      if (iz > row[u])
        row[u] = iz;
    }
  }
}

}  // namespace render
}  // namespace wall_building

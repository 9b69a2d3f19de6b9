#include "wall_building/vision/depth.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

namespace wall_building
{
namespace vision
{
bool DepthIntrinsics::valid() const
{
  return width > 0 && height > 0 && std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) &&
         std::isfinite(cy) && fx > 0 && fy > 0;
}

void reduceMinValid(const cv::Mat& depth, int block, cv::Mat& out)
{
  if (block < 1 || depth.empty() || depth.cols % block || depth.rows % block)
    throw std::invalid_argument("reduceMinValid: image size must be a non-zero multiple of the block");
  const int W = depth.cols / block, H = depth.rows / block;
  out.create(H, W, CV_32FC1);
  if (depth.type() == CV_16UC1)
  {
    // min over (v - 1) as unsigned: 0 (invalid) wraps to 65535 and never wins.
    std::vector<uint16_t> acc(W);
    for (int by = 0; by < H; ++by)
    {
      std::fill(acc.begin(), acc.end(), uint16_t(0xFFFF));
      for (int r = by * block; r < (by + 1) * block; ++r)
      {
        const uint16_t* p = depth.ptr<uint16_t>(r);
        for (int bx = 0; bx < W; ++bx)
        {
          uint16_t m = acc[bx];
          const uint16_t* q = p + bx * block;
          for (int i = 0; i < block; ++i)
          {
            const uint16_t v = uint16_t(q[i] - 1u);
            m = v < m ? v : m;
          }
          acc[bx] = m;
        }
      }
      float* o = out.ptr<float>(by);
      for (int bx = 0; bx < W; ++bx)
        o[bx] = acc[bx] == 0xFFFF ? 0.0f : (acc[bx] + 1.0f) * 1e-3f;
    }
  }
  else if (depth.type() == CV_32FC1)
  {
    std::vector<float> acc(W);
    for (int by = 0; by < H; ++by)
    {
      std::fill(acc.begin(), acc.end(), INFINITY);
      for (int r = by * block; r < (by + 1) * block; ++r)
      {
        const float* p = depth.ptr<float>(r);
        for (int bx = 0; bx < W; ++bx)
          for (int i = 0; i < block; ++i)
          {
            const float v = p[bx * block + i];
            if (v > 0 && v < acc[bx])  // NaN compares false
              acc[bx] = v;
          }
      }
      float* o = out.ptr<float>(by);
      for (int bx = 0; bx < W; ++bx)
        o[bx] = std::isfinite(acc[bx]) ? acc[bx] : 0.0f;
    }
  }
  else
    throw std::invalid_argument("reduceMinValid: depth must be CV_16UC1 [mm] or CV_32FC1 [m]");
}

ReducedGeometry::ReducedGeometry(const DepthIntrinsics& k, int block) : k_(k), block_(block)
{
  if (!k.valid() || block < 1 || k.width % block || k.height % block)
    throw std::invalid_argument("ReducedGeometry: invalid intrinsics or block");
  cols_ = k.width / block;
  rows_ = k.height / block;
  rx_.resize(cols_);
  ry_.resize(rows_);
  for (int c = 0; c < cols_; ++c)
    rx_[c] = float((block * (c + 0.5) - 0.5 - k.cx) / k.fx);
  for (int r = 0; r < rows_; ++r)
    ry_[r] = float((block * (r + 0.5) - 0.5 - k.cy) / k.fy);
}

void ReducedGeometry::altitudes(const cv::Mat& reduced, const Eigen::Vector3d& Rz, double r, cv::Mat& z) const
{
  z.create(rows_, cols_, CV_32FC1);
  const float a = float(Rz.x()), b = float(Rz.y()), c = float(Rz.z()), rr = float(r);
  for (int y = 0; y < rows_; ++y)
  {
    const float* d = reduced.ptr<float>(y);
    float* o = z.ptr<float>(y);
    const float base = b * ry_[y] + c;
    for (int x = 0; x < cols_; ++x)
      o[x] = d[x] > 0 ? d[x] * (a * rx_[x] + base) + rr : NAN;
  }
}

Eigen::Vector3d ReducedGeometry::ray(double col, double row) const
{
  return Eigen::Vector3d((block_ * (col + 0.5) - 0.5 - k_.cx) / k_.fx, (block_ * (row + 0.5) - 0.5 - k_.cy) / k_.fy, 1.0);
}

bool ReducedGeometry::onPlane(double col, double row, const Eigen::Isometry3d& T, double plane_z, Eigen::Vector2d& xy) const
{
  const Eigen::Vector3d d = T.linear() * ray(col, row);
  const double t = (plane_z - T.translation().z()) / d.z();
  if (!(t > 0) || !std::isfinite(t))
    return false;
  xy = (T.translation() + t * d).head<2>();
  return true;
}

GroundEstimate estimateGround(const cv::Mat& z_world, double cam_z, const GroundParams& p, double altimeter)
{
  GroundEstimate g;
  const int nbins = std::max(1, int(std::ceil(p.max_range / p.bin)));
  std::vector<int> hist(nbins + 1, 0);
  for (int y = 0; y < z_world.rows; ++y)
  {
    const float* z = z_world.ptr<float>(y);
    for (int x = 0; x < z_world.cols; ++x)
    {
      const double h = cam_z - z[x];
      if (!(h > 0))  // NaN too
        continue;
      ++g.valid_pixels;
      ++hist[std::min(nbins, int(h / p.bin))];
    }
  }
  int count = 0;
  for (int i = nbins; i >= 0; --i)
  {
    count += hist[i];
    if (count > p.min_pixels)
    {
      g.camera_height = (i + 0.5) * p.bin;
      g.valid = i < nbins;  // beyond the histogram: no ground in range
      break;
    }
  }
  if (!g.valid)
  {
    g.camera_height = NAN;
    return g;
  }
  if (g.camera_height > p.altimeter_above && std::isfinite(altimeter) && altimeter > 0)
    g.camera_height = (1.0 - p.altimeter_weight) * g.camera_height + p.altimeter_weight * altimeter;
  g.ground_z = cam_z - g.camera_height;
  return g;
}

double fineGroundZ(const cv::Mat& depth, const DepthIntrinsics& k, const Eigen::Isometry3d& T, double ground_z0,
                   double window, int iterations, int stride, int min_samples)
{
  if (!std::isfinite(ground_z0) || !(window > 0) || stride < 1 || depth.cols != k.width || depth.rows != k.height ||
      (depth.type() != CV_16UC1 && depth.type() != CV_32FC1))
    return NAN;
  const Eigen::Vector3d rz = T.linear().row(2).transpose();
  const double tz = T.translation().z(), scale = depth.type() == CV_16UC1 ? 1e-3 : 1.0;
  // The pixels near the first estimate (twice the kernel: the shift may move that far).
  std::vector<float> zs;
  zs.reserve(size_t(depth.rows / stride + 1) * size_t(depth.cols / stride + 1));
  for (int v = stride / 2; v < depth.rows; v += stride)
  {
    const double b = rz.y() * (v - k.cy) / k.fy + rz.z();
    for (int u = stride / 2; u < depth.cols; u += stride)
    {
      const double d = scale * (depth.type() == CV_16UC1 ? double(depth.at<uint16_t>(v, u)) : double(depth.at<float>(v, u)));
      if (!(d > 0) || !std::isfinite(d))
        continue;
      const double z = d * (rz.x() * (u - k.cx) / k.fx + b) + tz;
      if (std::abs(z - ground_z0) <= 2 * window)
        zs.push_back(float(z));
    }
  }
  double m = ground_z0;
  for (int it = 0; it < iterations; ++it)
  {
    double sum = 0;
    int n = 0;
    for (const float z : zs)
      if (std::abs(z - m) <= window)
      {
        sum += z;
        ++n;
      }
    if (n < min_samples)
      return NAN;
    const double next = sum / n;
    const bool done = std::abs(next - m) < 1e-4;
    m = next;
    if (done)
      break;
  }
  return m;
}

}  // namespace vision
}  // namespace wall_building

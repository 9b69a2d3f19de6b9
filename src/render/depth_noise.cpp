#include "wall_building/render/depth_noise.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <stdexcept>
#include <string>

namespace wall_building
{
namespace render
{
double normalQuantile(double p)
{
  // P. J. Acklam's rational approximation (relative error < 1.2e-9), refined by one Halley step.
  static const double a[] = { -3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                              1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00 };
  static const double b[] = { -5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                              6.680131188771972e+01, -1.328068155288572e+01 };
  static const double c[] = { -7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                              -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00 };
  static const double d[] = { 7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                              3.754408661907416e+00 };
  double x;
  if (p < 0.02425)
  {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  else if (p > 1 - 0.02425)
  {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  else
  {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

void DepthNoiseParams::validate() const
{
  auto bad = [](const std::string& what) { throw std::invalid_argument("depth noise: " + what); };
  if (!(subpixel >= 0 && subpixel < 10))
    bad("subpixel must be in [0, 10) px");
  if (!(baseline > 0 && baseline < 1))
    bad("baseline must be in (0, 1) m");
  if (correlation_px < 1 || correlation_px > 256)
    bad("correlation_px must be in [1, 256]");
  if (!(dropout_fraction >= 0 && dropout_fraction < 1))
    bad("dropout_fraction must be in [0, 1)");
  if (dropout_blob_px < 1 || dropout_blob_px > 256)
    bad("dropout_blob_px must be in [1, 256]");
  if (!(min_range >= 0 && max_range > min_range && max_range < 65.0))
    bad("need 0 <= min_range < max_range < 65 m");
}

DepthNoise::DepthNoise(int width, int height, double fx, const DepthNoiseParams& p, uint64_t seed)
  : w_(width), h_(height), fx_(fx), p_(p), rng_(seed)
{
  p_.validate();
  if (w_ <= 0 || h_ <= 0 || !(fx_ > 0))
    throw std::invalid_argument("depth noise: width, height and fx must be > 0");
  const int s = p_.correlation_px;
  gw_ = w_ / s + 2;
  gh_ = h_ / s + 2;
  grid_.resize(size_t(gw_) * gh_);
  rowbuf_.resize(gw_);
  auto axis = [s](int n, std::vector<int>* cell, std::vector<float>& t, std::vector<float>& inv_norm) {
    t.resize(n);
    inv_norm.resize(n);
    if (cell)
      cell->resize(n);
    for (int i = 0; i < n; ++i)
    {
      const double g = double(i) / s;
      const double f = g - std::floor(g);
      if (cell)
        (*cell)[i] = static_cast<int>(std::floor(g));
      t[i] = static_cast<float>(f);
      inv_norm[i] = static_cast<float>(1.0 / std::sqrt((1 - f) * (1 - f) + f * f));
    }
  };
  axis(w_, &col_cell_, col_t_, col_norm_);
  axis(h_, nullptr, row_t_, row_norm_);
  bw_ = (w_ + p_.dropout_blob_px - 1) / p_.dropout_blob_px;
  bh_ = (h_ + p_.dropout_blob_px - 1) / p_.dropout_blob_px;
  drop_.resize(size_t(bw_) * bh_);
  gauss_table_.resize(65536);
  for (int i = 0; i < 65536; ++i)  // normal quantile at (i + 0.5) / 65536 (Acklam's approximation)
    gauss_table_[i] = static_cast<float>(normalQuantile((i + 0.5) / 65536.0));
  z_row_.resize(w_);
  r_row_.resize(w_);
  noise_row_.resize(w_);
}

namespace
{
#ifdef __SSE2__
/// Exclusive suffix minimum of the four lanes (lane i: min of lanes i+1..3; lane 3: +inf).
inline __m128 suffixMinExclusive(__m128 v)
{
  const __m128 inf = _mm_set1_ps(INFINITY);
  const __m128 lanes012 = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1));
  const __m128 lanes01 = _mm_castsi128_ps(_mm_set_epi32(0, 0, -1, -1));
  // (v1, v2, v3, inf), then min with itself shifted by one and by two lanes
  __m128 s = _mm_or_ps(_mm_and_ps(_mm_castsi128_ps(_mm_srli_si128(_mm_castps_si128(v), 4)), lanes012),
                       _mm_andnot_ps(lanes012, inf));
  s = _mm_min_ps(s, _mm_or_ps(_mm_and_ps(_mm_castsi128_ps(_mm_srli_si128(_mm_castps_si128(s), 4)), lanes012),
                              _mm_andnot_ps(lanes012, inf)));
  s = _mm_min_ps(s, _mm_or_ps(_mm_and_ps(_mm_castsi128_ps(_mm_srli_si128(_mm_castps_si128(s), 8)), lanes01),
                              _mm_andnot_ps(lanes01, inf)));
  return s;
}
#endif
}  // namespace

void DepthNoise::occlusionShadows(const float* __restrict rr, float* __restrict zr, int w, float none)
{
  // zr[u] = 0 where rr[u] > min(rr[u+1..w-1]) + 0.5 px: a running minimum from the right.  With
  // SSE2 four columns at a time: the minimum within the block does not wait for the carry, so
  // only one min per block is on the dependency chain.  Exact (min and compare), same result.
  float min_r = none;
  int u = w - 1;
#ifdef __SSE2__
  for (const int blocks = w - w % 4; u >= blocks; --u)  // the columns right of the last full block
  {
    const float r = rr[u];
    zr[u] = r > min_r + 0.5f ? 0.0f : zr[u];
    min_r = std::min(min_r, r);
  }
  __m128 carry = _mm_set1_ps(min_r);
  const __m128 half = _mm_set1_ps(0.5f);
  for (int b = u - 3; b >= 0; b -= 4)
  {
    const __m128 r = _mm_loadu_ps(rr + b);
    const __m128 m = _mm_min_ps(suffixMinExclusive(r), carry);
    const __m128 hidden = _mm_cmpgt_ps(r, _mm_add_ps(m, half));
    _mm_storeu_ps(zr + b, _mm_andnot_ps(hidden, _mm_loadu_ps(zr + b)));
    const __m128 m0 = _mm_min_ps(r, m);  // lane 0: the minimum of everything from b on
    carry = _mm_shuffle_ps(m0, m0, 0);
  }
#else
  for (; u >= 0; --u)
  {
    const float r = rr[u];
    zr[u] = r > min_r + 0.5f ? 0.0f : zr[u];
    min_r = std::min(min_r, r);
  }
#endif
}

namespace
{
/// SplitMix64: a fast, well-mixed generator for the per-frame bulk draws.
struct SplitMix64
{
  uint64_t s;
  uint64_t operator()()
  {
    uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
};
}  // namespace

void DepthNoise::fillGrid()
{
  // N(0, 1) grid values: a 16-bit uniform index into a table of the normal quantiles (a
  // 65536-level discretisation of the normal distribution), four per 64-bit draw.
  SplitMix64 mix{ rng_() };
  const float* q = gauss_table_.data();
  size_t i = 0;
  while (i < grid_.size())
  {
    uint64_t r = mix();
    for (int k = 0; k < 4 && i < grid_.size(); ++k, r >>= 16)
      grid_[i++] = q[r & 0xffff];
  }
  // Dropout blobs: their number is binomial, their places uniform.
  std::fill(drop_.begin(), drop_.end(), 0);
  if (p_.dropout_fraction > 0)
  {
    const long n = std::binomial_distribution<long>(static_cast<long>(drop_.size()), p_.dropout_fraction)(rng_);
    for (long k = 0; k < n; ++k)
      drop_[mix() % drop_.size()] = 1;
  }
}

void DepthNoise::apply(const cv::Mat& inv_depth, cv::Mat& out_mm)
{
  if (inv_depth.type() != CV_32FC1 || inv_depth.rows != h_ || inv_depth.cols != w_)
    throw std::invalid_argument("depth noise: inverse depth must be CV_32FC1 of the image size");
  if (out_mm.type() != CV_16UC1 || out_mm.rows != h_ || out_mm.cols != w_)
    throw std::invalid_argument("depth noise: output must be CV_16UC1 of the image size");
  if (p_.noise)
    fillGrid();
  const float fb = static_cast<float>(fx_ * p_.baseline);
  const float k = static_cast<float>(p_.subpixel / (fx_ * p_.baseline));
  const float zmin = static_cast<float>(p_.min_range), zmax = static_cast<float>(p_.max_range);
  const int s = p_.correlation_px;
  const float BIG = 1e30f;  // right-image column of "no surface": occluded by anything
  const bool band = p_.left_band;
  float* __restrict zr = z_row_.data();
  float* __restrict rr = r_row_.data();
  float* __restrict rb = rowbuf_.data();
  const int bp = p_.dropout_blob_px;
  const float* __restrict ct = col_t_.data();
  const float* __restrict cn = col_norm_.data();
  const int w = w_;
  for (int v = 0; v < h_; ++v)
  {
    const float* __restrict iz = inv_depth.ptr<float>(v);
    uint16_t* __restrict out = out_mm.ptr<uint16_t>(v);
    // Ideal depth, range limits, left band (the match u - f B / z must lie in the right image).
    // Written without branches so that the compiler vectorises it.
    for (int u = 0; u < w; ++u)
    {
      const float inv = iz[u];
      const float z = 1.0f / std::max(inv, 1e-30f);  // no surface: 1e30, beyond any range
      const float d = fb * inv;
      const float fu = static_cast<float>(u);
      const bool ok = (z >= zmin) & (z <= zmax) & ((!band) | (fu >= d));
      zr[u] = ok ? z : 0.0f;
      rr[u] = inv > 0 ? fu - d : BIG;
    }
    // Occlusion shadows: a pixel whose right-image position lies right of that of a pixel to its
    // right is hidden from the right imager by that (nearer) surface.
    if (p_.occlusion_shadows)
      occlusionShadows(rr, zr, w, BIG);
    if (p_.noise)
    {
      // The row of the correlated field (linear within each grid cell, renormalised) and of the
      // dropout blobs, then one branch-free pass.
      const int gy = v / s;
      const float ty = row_t_[v], ny = row_norm_[v];
      const float* __restrict g0 = &grid_[size_t(gy) * gw_];
      const float* __restrict g1 = g0 + gw_;
      for (int j = 0; j < gw_; ++j)
        rb[j] = ((1 - ty) * g0[j] + ty * g1[j]) * ny;
      // Grid cell by grid cell (column u lies in cell u / s): no per-pixel gather.
      float* __restrict nrow = noise_row_.data();
      for (int j = 0, u = 0; u < w; ++j)
      {
        const float a = rb[j], b = rb[j + 1];
        for (const int end = std::min(w, (j + 1) * s); u < end; ++u)
          nrow[u] = ((1 - ct[u]) * a + ct[u] * b) * cn[u];
      }
      // (the range limits hold for the measured depth: a pixel just inside the minimum range,
      // e.g. a landing leg, must not be reported below it: rostest sim_cameras, session 10)
      for (int u = 0; u < w; ++u)
      {
        const float z = zr[u];
        const float zn = z + z * z * k * nrow[u];
        zr[u] = (z > 0.0f) & (zn >= zmin) & (zn <= zmax) ? zn : 0.0f;
      }
      // Dropout blobs (1 % of them): only the dropped ones are visited.
      const uint8_t* __restrict drop = &drop_[size_t(v / bp) * bw_];
      for (int b = 0; b < bw_; ++b)
        if (drop[b])
          std::fill(zr + b * bp, zr + std::min(w, (b + 1) * bp), 0.0f);
    }
    for (int u = 0; u < w; ++u)
    {
      const float mm = std::min(zr[u] * 1000.0f + 0.5f, 65535.0f);
      out[u] = static_cast<uint16_t>(mm);
    }
  }
}

}  // namespace render
}  // namespace wall_building

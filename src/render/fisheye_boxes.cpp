// FisheyeRenderer, the boxes: which pixels a box can cover (its projected outline), the ray/box
// slab test (SSE2, four pixels at a time), the cached image of the own UAV's parts.
#include "wall_building/render/fisheye_renderer.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>

#include "render_util.h"

namespace wall_building
{
namespace render
{
bool FisheyeRenderer::boxRect(const Box& box, const Eigen::Isometry3d& cam_T_world, cv::Rect& rect) const
{
  Spans sp;
  if (!boxSpans(box, cam_T_world, sp))
    return false;
  int c0 = w_, c1 = -1;
  for (int r = sp.r0; r <= sp.r1; ++r)
  {
    c0 = std::min(c0, sp.lo[r - sp.r0]);
    c1 = std::max(c1, sp.hi[r - sp.r0]);
  }
  rect = cv::Rect(c0, sp.r0, c1 - c0 + 1, sp.r1 - sp.r0 + 1);
  return c1 >= c0;
}

void FisheyeRenderer::Spans::full(int w, int h)
{
  r0 = 0;
  r1 = h - 1;
  lo.assign(h, 0);
  hi.assign(h, w - 1);
}

bool FisheyeRenderer::boxSpans(const Box& box, const Eigen::Isometry3d& cam_T_world, Spans& sp) const
{
  if (!box.centre.allFinite() || !box.rotation.allFinite() || !box.half.allFinite())
    return false;
  if (exhaustive_)
  {
    sp.full(w_, h_);
    return true;
  }
  const Eigen::Vector3d c = cam_T_world * box.centre;
  const Eigen::Matrix3d R = cam_T_world.linear() * box.rotation;
  // Camera inside (or touching) the box, or the box covers the backward axis: every pixel may see it.
  const Eigen::Vector3d local = R.transpose() * (-c);
  if ((local.array().abs() <= box.half.array() + 0.01).all())
  {
    sp.full(w_, h_);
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
      sp.full(w_, h_);
      return true;
    }
  }
  Eigen::Vector3d corner[8];
  for (int k = 0; k < 8; ++k)
    corner[k] = c + R * Eigen::Vector3d((k & 1 ? 1 : -1) * box.half.x(), (k & 2 ? 1 : -1) * box.half.y(),
                                        (k & 4 ? 1 : -1) * box.half.z());
  const double amax = model_.maxAngle();
  const double aclamp = amax + 1.0 * DEG;
  double rmin = INFINITY, rmax = -INFINITY;
  bool any_in = false;
  // The projected edges, as polylines of (row, col): every pixel of the box's image lies on a row
  // between the leftmost and rightmost edge crossing of that row.
  std::vector<Eigen::Vector2d>& pts = scratch_pts_;
  std::vector<int>& ends = scratch_ends_;
  pts.clear();
  ends.clear();
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1)
    {
      if (a & bit)
        continue;  // each edge once: from the corner with the bit clear
      const Eigen::Vector3d& pa = corner[a];
      const Eigen::Vector3d& pb = corner[a | bit];
      const double ang = std::acos(std::max(-1.0, std::min(1.0, pa.normalized().dot(pb.normalized()))));
      const int n = std::max(1, std::min(256, static_cast<int>(std::ceil(ang / (2.0 * DEG)))));
      for (int k = 0; k <= n; ++k)
      {
        Eigen::Vector3d p = pa + (pb - pa) * (double(k) / n);
        const double rho = p.head<2>().norm();
        const double angle = std::atan2(rho, p.z());
        if (angle > 175.0 * DEG)
        {
          sp.full(w_, h_);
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
        pts.emplace_back(row, col);
      }
      ends.push_back(static_cast<int>(pts.size()));
    }
  if (!any_in)
    return false;
  const int margin = 2;  // [px] curvature of the edges between samples, pixel centres
  const int r0 = std::max(0, static_cast<int>(std::floor(rmin)) - margin);
  const int r1 = std::min(h_ - 1, static_cast<int>(std::ceil(rmax)) + margin);
  if (r0 > r1)
    return false;
  const int n = r1 - r0 + 1;
  std::vector<int> lo(n, INT_MAX), hi(n, INT_MIN);
  auto mark = [&](int r, double col) {
    if (r < r0 || r > r1)
      return;
    lo[r - r0] = std::min(lo[r - r0], static_cast<int>(std::floor(col)));
    hi[r - r0] = std::max(hi[r - r0], static_cast<int>(std::ceil(col)));
  };
  int begin = 0;
  for (const int end : ends)
  {
    for (int k = begin; k + 1 < end; ++k)
    {
      const Eigen::Vector2d& a = pts[k];
      const Eigen::Vector2d& b = pts[k + 1];
      mark(static_cast<int>(std::floor(a.x())), a.y());
      mark(static_cast<int>(std::ceil(a.x())), a.y());
      mark(static_cast<int>(std::floor(b.x())), b.y());
      mark(static_cast<int>(std::ceil(b.x())), b.y());
      const double ra = std::min(a.x(), b.x()), rb = std::max(a.x(), b.x());
      for (int r = std::max(r0, static_cast<int>(std::ceil(ra))); r <= std::min(r1, static_cast<int>(std::floor(rb))); ++r)
        mark(r, a.y() + (b.y() - a.y()) * ((r - a.x()) / (b.x() - a.x())));
    }
    begin = end;
  }
  // Widen by the margin in both directions (rows near the top and bottom extremes included).
  sp.r0 = r0;
  sp.r1 = r1;
  sp.lo.assign(n, INT_MAX);
  sp.hi.assign(n, INT_MIN);
  bool any = false;
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - margin); j <= std::min(n - 1, i + margin); ++j)
      if (lo[j] <= hi[j])
      {
        sp.lo[i] = std::max(0, std::min(sp.lo[i], lo[j] - margin));
        sp.hi[i] = std::min(w_ - 1, std::max(sp.hi[i], hi[j] + margin));
        any = any || sp.lo[i] <= sp.hi[i];
      }
  return any;
}

FisheyeRenderer::BoxRay FisheyeRenderer::boxRay(const Box& box, const Eigen::Isometry3d& cam_T_world, bool transparent) const
{
  BoxRay b;
  b.M = (box.rotation.transpose() * cam_T_world.linear().transpose()).cast<float>();
  const Eigen::Vector3d cam = cam_T_world.inverse().translation();
  const Eigen::Vector3d od = box.rotation.transpose() * (cam - box.centre);
  for (int a = 0; a < 3; ++a)
  {
    b.lo[a] = float(-box.half(a) - od(a));
    b.hi[a] = float(box.half(a) - od(a));
  }
  b.t_min = static_cast<float>(std::max(0.0, (cam - box.centre).norm() - box.half.norm()));
  const float cols[3] = { box.colour.b, box.colour.g, box.colour.r };
  for (int f = 0; f < 6; ++f)
  {
    const Eigen::Vector3d n = (f & 1 ? -1.0 : 1.0) * box.rotation.col(f / 2);
    const float s = static_cast<float>(p_.brightness) * (transparent ? 1.0f : shade(n));
    for (int ch = 0; ch < 3; ++ch)
    {
      b.face[f][ch] = std::min(255.0f, cols[ch] * s);
      b.face[6 + f][ch] = std::min(255.0f, 0.35f * static_cast<float>(p_.brightness) * cols[ch]);  // seen from inside
    }
  }
  for (int f = 0; f < 12; ++f)
    for (int ch = 0; ch < 3; ++ch)
      b.face8[f][ch] = sat(b.face[f][ch]);
  return b;
}

inline bool FisheyeRenderer::hit(const BoxRay& b, float ex, float ey, float ez, float& t, int& face)
{
  const float d[3] = { b.M(0, 0) * ex + b.M(0, 1) * ey + b.M(0, 2) * ez, b.M(1, 0) * ex + b.M(1, 1) * ey + b.M(1, 2) * ez,
                       b.M(2, 0) * ex + b.M(2, 1) * ey + b.M(2, 2) * ez };
  float tn = -INF, tf = INF;
  int fn = 0, ff = 0;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0f)
    {
      if (b.lo[a] > 0 || b.hi[a] < 0)
        return false;
      continue;
    }
    const float inv = 1.0f / d[a];
    const bool pos = d[a] > 0;  // enters through the -side plane
    const float te = (pos ? b.lo[a] : b.hi[a]) * inv, tx = (pos ? b.hi[a] : b.lo[a]) * inv;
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
  if (tn > tf || tf <= 0)
    return false;
  if (tn > 0)
  {
    t = tn;
    face = fn;
  }
  else  // the camera is inside: the inside of the exit face
  {
    t = tf;
    face = 6 + ff;
  }
  return true;
}

void FisheyeRenderer::drawBox(const Box& box, const Eigen::Isometry3d& cam_T_world, const Spans& sp, cv::Mat& bgr,
                              bool transparent)
{
  const BoxRay b = boxRay(box, cam_T_world, transparent);
  const float alpha = static_cast<float>(p_.wing_alpha);
  // Raw pointers: the byte stores into the image may alias anything reached through `this`.
  const float *RX = rx_.data(), *RY = ry_.data(), *RZ = rz_.data();
  const uint8_t* mask = mask_.data();
  float* tbuf = tbuf_.data();
  const int w = w_;
  auto shadePixel = [&](uint8_t* row, int c, size_t i) {
    float t;
    int f;
    if (!mask[i] || tbuf[i] <= b.t_min || !hit(b, RX[i], RY[i], RZ[i], t, f) || t >= tbuf[i])
      return;
    uint8_t* px = row + 3 * c;
    if (transparent)
    {
      for (int ch = 0; ch < 3; ++ch)
        px[ch] = sat((1 - alpha) * px[ch] + alpha * b.face[f][ch]);
      return;
    }
    tbuf[i] = t;
    px[0] = b.face8[f][0];
    px[1] = b.face8[f][1];
    px[2] = b.face8[f][2];
  };
#ifdef __SSE2__
  // Four pixels at a time find the candidates; shadePixel decides each (identical arithmetic).
  const __m128 m00 = _mm_set1_ps(b.M(0, 0)), m01 = _mm_set1_ps(b.M(0, 1)), m02 = _mm_set1_ps(b.M(0, 2));
  const __m128 m10 = _mm_set1_ps(b.M(1, 0)), m11 = _mm_set1_ps(b.M(1, 1)), m12 = _mm_set1_ps(b.M(1, 2));
  const __m128 m20 = _mm_set1_ps(b.M(2, 0)), m21 = _mm_set1_ps(b.M(2, 1)), m22 = _mm_set1_ps(b.M(2, 2));
  const __m128 lo[3] = { _mm_set1_ps(b.lo[0]), _mm_set1_ps(b.lo[1]), _mm_set1_ps(b.lo[2]) };
  const __m128 hi[3] = { _mm_set1_ps(b.hi[0]), _mm_set1_ps(b.hi[1]), _mm_set1_ps(b.hi[2]) };
  const __m128 tmin = _mm_set1_ps(b.t_min), one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps();
#endif
  for (int r = sp.r0; r <= sp.r1; ++r)
  {
    uint8_t* row = bgr.ptr<uint8_t>(r);
    const size_t row0 = size_t(r) * w;
    const int c1 = sp.hi[r - sp.r0];
    int c = sp.lo[r - sp.r0];
#ifdef __SSE2__
    for (; c + 3 <= c1; c += 4)
    {
      const size_t i = row0 + c;
      uint32_t m4;
      std::memcpy(&m4, mask + i, 4);
      if (!m4)
        continue;
      const int lens = (m4 & 0xffu ? 1 : 0) | (m4 & 0xff00u ? 2 : 0) | (m4 & 0xff0000u ? 4 : 0) | (m4 & 0xff000000u ? 8 : 0);
      const __m128 tb = _mm_loadu_ps(tbuf + i);
      const int active = _mm_movemask_ps(_mm_cmpgt_ps(tb, tmin)) & lens;  // in the lens, not behind
      if (!active)
        continue;
      const __m128 ex = _mm_loadu_ps(RX + i), ey = _mm_loadu_ps(RY + i), ez = _mm_loadu_ps(RZ + i);
      const __m128 d[3] = {
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(m00, ex), _mm_mul_ps(m01, ey)), _mm_mul_ps(m02, ez)),
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(m10, ex), _mm_mul_ps(m11, ey)), _mm_mul_ps(m12, ez)),
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(m20, ex), _mm_mul_ps(m21, ey)), _mm_mul_ps(m22, ez))
      };
      __m128 te[3], tx[3];
      for (int a = 0; a < 3; ++a)
      {
        const __m128 inv = _mm_div_ps(one, d[a]);
        const __m128 t1 = _mm_mul_ps(lo[a], inv), t2 = _mm_mul_ps(hi[a], inv);
        te[a] = _mm_min_ps(t1, t2);
        tx[a] = _mm_max_ps(t1, t2);
      }
      const __m128 tn = _mm_max_ps(_mm_max_ps(te[0], te[1]), te[2]);
      const __m128 tf = _mm_min_ps(_mm_min_ps(tx[0], tx[1]), tx[2]);
      const __m128 front = _mm_cmpgt_ps(tn, zero);  // t = tn > 0 ? tn : tf (inside: the exit face)
      const __m128 t = _mm_or_ps(_mm_and_ps(front, tn), _mm_andnot_ps(front, tf));
      const __m128 hitm = _mm_and_ps(_mm_and_ps(_mm_cmple_ps(tn, tf), _mm_cmpgt_ps(tf, zero)), _mm_cmplt_ps(t, tb));
      // Rays parallel to a face through the camera give NaN: shadePixel decides those.
      const int nan = _mm_movemask_ps(_mm_or_ps(_mm_cmpunord_ps(tn, tn), _mm_cmpunord_ps(tf, tf))) & active;
      const int hits = _mm_movemask_ps(hitm) & active & ~nan;
      if (hits)
      {
        // Face index as in hit(): the first axis whose slab bounds t, 2 axis + 1 on its -side.
        auto sel = [](__m128 m, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); };
        const __m128 two = _mm_set1_ps(2.0f), six = _mm_set1_ps(6.0f);
        const __m128 pos[3] = { _mm_cmpgt_ps(d[0], zero), _mm_cmpgt_ps(d[1], zero), _mm_cmpgt_ps(d[2], zero) };
        const __m128 neg1 = _mm_and_ps(one, pos[2]);  // entering through -z when going up
        __m128 fe = _mm_add_ps(_mm_mul_ps(two, two), neg1);  // z: 4 + (d > 0)
        fe = sel(_mm_cmpeq_ps(te[1], tn), _mm_add_ps(two, _mm_and_ps(one, pos[1])), fe);
        fe = sel(_mm_cmpeq_ps(te[0], tn), _mm_and_ps(one, pos[0]), fe);
        __m128 fx = _mm_add_ps(_mm_mul_ps(two, two), _mm_andnot_ps(pos[2], one));  // exits -z going down
        fx = sel(_mm_cmpeq_ps(tx[1], tf), _mm_add_ps(two, _mm_andnot_ps(pos[1], one)), fx);
        fx = sel(_mm_cmpeq_ps(tx[0], tf), _mm_andnot_ps(pos[0], one), fx);
        const __m128 face = sel(front, fe, _mm_add_ps(six, fx));
        alignas(16) float tt[4];
        alignas(16) int ff[4];
        _mm_store_ps(tt, t);
        _mm_store_si128(reinterpret_cast<__m128i*>(ff), _mm_cvttps_epi32(face));
        for (int l = 0; l < 4; ++l)
          if (hits & (1 << l))
          {
            uint8_t* px = row + 3 * (c + l);
            const int f = ff[l];
            if (transparent)
            {
              for (int ch = 0; ch < 3; ++ch)
                px[ch] = sat((1 - alpha) * px[ch] + alpha * b.face[f][ch]);
              continue;
            }
            tbuf[i + l] = tt[l];
            px[0] = b.face8[f][0];
            px[1] = b.face8[f][1];
            px[2] = b.face8[f][2];
          }
      }
      for (int l = 0; l < 4; ++l)
        if (nan & (1 << l))
          shadePixel(row, c + l, i + l);
    }
#endif
    for (; c <= c1; ++c)
      shadePixel(row, c, row0 + c);
  }
}

void FisheyeRenderer::drawSelf(const Scene& scene, const Eigen::Isometry3d& cam_T_world, cv::Mat& bgr)
{
  // The own UAV's parts are rigid with the camera: their image changes only with the mount, so
  // it is cached (ray length and box face per pixel) and rebuilt when their camera-frame pose changes.
  std::vector<const Box*> parts;
  std::vector<double> key;
  for (const Box& b : scene.boxes)
    if (b.self && b.material == Material::OPAQUE)
    {
      parts.push_back(&b);
      const Eigen::Vector3d c = cam_T_world * b.centre;
      const Eigen::Matrix3d R = cam_T_world.linear() * b.rotation;
      key.insert(key.end(), c.data(), c.data() + 3);
      key.insert(key.end(), R.data(), R.data() + 9);
      key.insert(key.end(), b.half.data(), b.half.data() + 3);
    }
  if (parts.empty() || parts.size() > 255)
    return;
  bool same = key.size() == self_key_.size();
  for (size_t k = 0; same && k < key.size(); ++k)
    same = std::abs(key[k] - self_key_[k]) < 1e-6;
  if (!same)
  {
    ++self_builds_;
    self_key_ = key;
    std::vector<float> t_all(size_t(w_) * h_, INF);
    std::vector<uint16_t> code_all(size_t(w_) * h_, 0);
    for (size_t p = 0; p < parts.size(); ++p)
    {
      Spans sp;
      if (!boxSpans(*parts[p], cam_T_world, sp))
        continue;
      const BoxRay b = boxRay(*parts[p], cam_T_world, false);
      for (int r = sp.r0; r <= sp.r1; ++r)
        for (int c = sp.lo[r - sp.r0]; c <= sp.hi[r - sp.r0]; ++c)
        {
          const size_t i = size_t(r) * w_ + c;
          float t;
          int f;
          if (mask_[i] && hit(b, rx_[i], ry_[i], rz_[i], t, f) && t < t_all[i])
          {
            t_all[i] = t;
            code_all[i] = static_cast<uint16_t>(12 * p + f);
          }
        }
    }
    // Kept as a list of the covered pixels: the per-frame pass touches only those.
    self_px_.clear();
    for (size_t i = 0; i < t_all.size(); ++i)
      if (t_all[i] < INF)
        self_px_.push_back({ static_cast<uint32_t>(i), t_all[i], code_all[i] });
  }
  std::vector<BoxRay> rays;
  rays.reserve(parts.size());
  for (const Box* b : parts)
    rays.push_back(boxRay(*b, cam_T_world, false));  // shading follows the sun
  float* tbuf = tbuf_.data();
  uint8_t* img = bgr.ptr<uint8_t>(0);
  const size_t step = bgr.step[0];
  for (const SelfPixel& sp : self_px_)
  {
    if (sp.t >= tbuf[sp.index])
      continue;
    tbuf[sp.index] = sp.t;
    const uint8_t* col = rays[sp.code / 12].face8[sp.code % 12];
    uint8_t* px = img + (sp.index / w_) * step + 3 * (sp.index % w_);
    px[0] = col[0];
    px[1] = col[1];
    px[2] = col[2];
  }
}

}  // namespace render
}  // namespace wall_building

// FisheyeRenderer: set-up, the frame pipeline, ground and sky.  Boxes: fisheye_boxes.cpp.
#include "wall_building/render/fisheye_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "render_util.h"

namespace wall_building
{
namespace render
{
namespace
{
constexpr size_t NOISE_TABLE = size_t(1) << 21;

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
  tground_.resize(n);
  row_x_.resize(w_);
  row_y_.resize(w_);
  row_fine_.resize(w_);
  row_coarse_.resize(w_);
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
  mask3_.resize(3 * n);
  for (size_t i = 0; i < n; ++i)
    mask3_[3 * i] = mask3_[3 * i + 1] = mask3_[3 * i + 2] = mask_[i];
  // Sand colour of every (fine texel / 4, coarse texel / 16), exposure gain included: small
  // enough (3 KB) to stay in the L1 cache.
  sand_lut_.resize(64 * 16);
  const Colour& sand = p_.ground.sand;
  for (int f = 0; f < 64; ++f)
    for (int c = 0; c < 16; ++c)
    {
      const float k = static_cast<float>(p_.brightness) * texture_.fineFactor(uint8_t(4 * f + 2)) *
                      texture_.coarseFactor(uint8_t(16 * c + 8));
      uint8_t* e = sand_lut_[size_t(f) * 16 + c].data();
      e[0] = sat(sand.b * k);
      e[1] = sat(sand.g * k);
      e[2] = sat(sand.r * k);
    }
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
  if (!world_T_cam.matrix().allFinite())
  {
    bgr.setTo(cv::Scalar(0, 0, 0));  // nothing is seen from nowhere
    return;
  }
  // 1. ray length to the ground; 2. the own UAV's parts and the opaque boxes, nearest first (so
  // that farther ones mostly fail the cheap bounding-sphere test); 3. ground and sky colour where
  // nothing nearer was drawn; 4. transparent boxes blended over; 5. exposure and noise.
  const Eigen::Isometry3d cam_T_world = world_T_cam.inverse();
  groundDistance(scene, world_T_cam);
  if (!exhaustive_)
    drawSelf(scene, cam_T_world, bgr);
  order_.clear();
  const Eigen::Vector3d cam = world_T_cam.translation();
  for (size_t i = 0; i < scene.boxes.size(); ++i)
  {
    const Box& b = scene.boxes[i];
    if (b.material == Material::OPAQUE && (exhaustive_ || !b.self))
      order_.emplace_back((cam - b.centre).norm() - b.half.norm(), i);
  }
  std::sort(order_.begin(), order_.end());
  Spans& sp = spans_;
  for (const auto& o : order_)
    if (boxSpans(scene.boxes[o.second], cam_T_world, sp))
      drawBox(scene.boxes[o.second], cam_T_world, sp, bgr, false);
  drawBackground(scene, world_T_cam, bgr);
  for (const Box& box : scene.boxes)
    if (box.material == Material::TRANSPARENT && boxSpans(box, cam_T_world, sp))
      drawBox(box, cam_T_world, sp, bgr, true);
  // Sensor noise (the exposure gain is in every colour already); black beyond the lens circle.
  const size_t need = size_t(3) * w_ * h_;
  const bool noisy = p_.noise_sigma > 0 && need <= NOISE_TABLE;
  const int8_t* nz = noisy ? noise_.data() + std::uniform_int_distribution<size_t>(0, NOISE_TABLE - need)(rng_) : nullptr;
  const uint8_t* m3 = mask3_.data();
  for (int r = 0; r < h_; ++r)
  {
    uint8_t* __restrict px = bgr.ptr<uint8_t>(r);
    const uint8_t* __restrict m = m3 + size_t(3) * r * w_;
    const int n3 = 3 * w_;
    if (noisy)
    {
      const int8_t* __restrict n = nz + size_t(3) * r * w_;
      for (int k = 0; k < n3; ++k)
      {
        const int v = int(px[k]) + n[k];
        px[k] = m[k] ? static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)) : 0;
      }
    }
    else
      for (int k = 0; k < n3; ++k)
        px[k] = m[k] ? px[k] : 0;
  }
}

namespace
{
/// Ray length to the plane z = 0 of n unit rays (camera frame) for the world z row (r0, r1, r2)
/// of the camera rotation and camera height oz (inf: no ground), into both tg and tb.
void groundLengths(const float* __restrict ex, const float* __restrict ey, const float* __restrict ez, size_t n,
                   float r0, float r1, float r2, float oz, bool ground, float* __restrict tg, float* __restrict tb)
{
  for (size_t i = 0; i < n; ++i)
  {
    const float dz = r0 * ex[i] + r1 * ey[i] + r2 * ez[i];
    const float t = ground && dz < -1e-6f ? -oz / dz : INF;
    tg[i] = t;
    tb[i] = t;
  }
}
}  // namespace

void FisheyeRenderer::groundDistance(const Scene& scene, const Eigen::Isometry3d& world_T_cam)
{
  const Eigen::Matrix3f R = world_T_cam.linear().cast<float>();
  const float oz = static_cast<float>(world_T_cam.translation().z());
  groundLengths(rx_.data(), ry_.data(), rz_.data(), size_t(w_) * h_, R(2, 0), R(2, 1), R(2, 2), oz,
                scene.ground && oz > 0, tground_.data(), tbuf_.data());
}

namespace
{
/// Texel of (x, y) in an n x n tile (n a power of 2) at per_m texels per metre, |x|, |y| < 1e6 m.
inline int texel(float x, float y, float per_m, int n)
{
  const float sx = x * per_m, sy = y * per_m;
  int ix = static_cast<int>(sx), iy = static_cast<int>(sy);
  ix -= sx < static_cast<float>(ix);  // floor
  iy -= sy < static_cast<float>(iy);
  return (iy & (n - 1)) * n + (ix & (n - 1));
}

/// For n pixels of a row with rays (ex, ey, ez) (camera frame) and ground distance tg, camera
/// rotation R (row-major, camera -> world) and position (ox, oy): the index of the fine texel
/// (GroundTexture::fineAll, level by the pixel footprint) and of the coarse texel.  Branch-free
/// so that it vectorises; garbage where there is no ground, never read there.
void groundRow(const float* __restrict ex, const float* __restrict ey, const float* __restrict ez,
               const float* __restrict tg, int n, const float* __restrict R, float ox, float oy, float pixel_angle,
               float* __restrict X, float* __restrict Y, int* __restrict fine, int* __restrict coarse)
{
  using T = GroundTexture;
  const float R00 = R[0], R01 = R[1], R02 = R[2], R10 = R[3], R11 = R[4], R12 = R[5], R20 = R[6], R21 = R[7],
              R22 = R[8];
  for (int c = 0; c < n; ++c)
  {
    const float t = std::min(tg[c], 1e7f);
    const float dz = R20 * ex[c] + R21 * ey[c] + R22 * ez[c];
    float x = ox + t * (R00 * ex[c] + R01 * ey[c] + R02 * ez[c]);
    float y = oy + t * (R10 * ex[c] + R11 * ey[c] + R12 * ez[c]);
    const bool far = !((std::abs(x) < 1e6f) & (std::abs(y) < 1e6f));
    x = far ? 0.0f : x;
    y = far ? 0.0f : y;
    X[c] = x;
    Y[c] = y;
    const float footprint = t * pixel_angle / std::max(0.2f, -dz);
    const int i0 = texel(x, y, 100.0f, T::FINE0), i1 = T::FINE1_OFFSET + texel(x, y, 25.0f, T::FINE1);
    fine[c] = footprint < T::FOOTPRINT0 ? i0 : (footprint < T::FOOTPRINT1 ? i1 : T::FINE_MEAN);
    coarse[c] = texel(x, y, 2.0f, T::COARSE);
  }
}
}  // namespace

void FisheyeRenderer::drawBackground(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& bgr)
{
  const Eigen::Matrix3f R = world_T_cam.linear().cast<float>();
  const float Rf[9] = { R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2) };
  const float ox = float(world_T_cam.translation().x()), oy = float(world_T_cam.translation().y());
  const float gain = static_cast<float>(p_.brightness);
  const uint8_t sky0 = sat(gain * p_.sky.b), sky1 = sat(gain * p_.sky.g), sky2 = sat(gain * p_.sky.r);
  const std::array<uint8_t, 3>* lut = sand_lut_.data();
  const float pixel_angle = static_cast<float>(1.0 / std::abs(model_.params().pol[0]));  // [rad] near the centre
  // Raw pointers and copies: the byte stores into the image may alias anything reached via `this`.
  const float *RX = rx_.data(), *RY = ry_.data(), *RZ = rz_.data(), *tground = tground_.data(), *tbuf = tbuf_.data();
  const uint8_t* mask = mask_.data();
  const uint8_t* fine_tex = texture_.fineAll();
  const uint8_t* coarse_tex = texture_.coarseTexels();
  struct Mark
  {
    float cx, cy, ax, ay, hx, hy;
    uint8_t b, g, r;
  };
  std::vector<Mark> marks;
  for (const GroundMarking& m : scene.markings)
    marks.push_back({ float(m.centre.x()), float(m.centre.y()), float(m.axis.x()), float(m.axis.y()), float(m.half.x()),
                      float(m.half.y()), sat(gain * m.colour.b), sat(gain * m.colour.g), sat(gain * m.colour.r) });
  const Mark* mk = marks.data();
  const size_t nm = marks.size();
  const int w = w_;
  float* X = row_x_.data();
  float* Y = row_y_.data();
  int* IF = row_fine_.data();
  int* IC = row_coarse_.data();
  for (int r = 0; r < h_; ++r)
  {
    const size_t row0 = size_t(r) * w;
    groundRow(RX + row0, RY + row0, RZ + row0, tground + row0, w, Rf, ox, oy, pixel_angle, X, Y, IF, IC);
    uint8_t* px = bgr.ptr<uint8_t>(r);
    for (int c = 0; c < w; ++c, px += 3)
    {
      const size_t i = row0 + c;
      const float t = tground[i];
      if (!mask[i] || tbuf[i] < t)
        continue;  // outside the lens or something nearer drawn
      if (t == INF)
      {
        px[0] = sky0;
        px[1] = sky1;
        px[2] = sky2;
        continue;
      }
      const Mark* mark = nullptr;
      for (size_t k = 0; k < nm; ++k)
      {
        const float mx = X[c] - mk[k].cx, my = Y[c] - mk[k].cy;
        if (std::abs(mx * mk[k].ax + my * mk[k].ay) <= mk[k].hx && std::abs(my * mk[k].ax - mx * mk[k].ay) <= mk[k].hy)
        {
          mark = mk + k;
          break;
        }
      }
      if (mark)
      {
        px[0] = mark->b;
        px[1] = mark->g;
        px[2] = mark->r;
        continue;
      }
      const uint8_t* col = lut[size_t(fine_tex[IF[c]] >> 2) * 16 + (coarse_tex[IC[c]] >> 4)].data();
      px[0] = col[0];
      px[1] = col[1];
      px[2] = col[2];
    }
  }
}

}  // namespace render
}  // namespace wall_building

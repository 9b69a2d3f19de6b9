#include "wall_building/render/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace wall_building
{
namespace render
{
void GroundTextureParams::validate() const
{
  auto ok = [](const Colour& c) {
    return c.b >= 0 && c.b <= 255 && c.g >= 0 && c.g <= 255 && c.r >= 0 && c.r <= 255;
  };
  if (!ok(sand))
    throw std::invalid_argument("ground texture: sand colour channels must be in [0, 255]");
  if (!(fine_contrast >= 0 && fine_contrast < 0.5 && coarse_contrast >= 0 && coarse_contrast < 0.5))
    throw std::invalid_argument("ground texture: contrasts must be in [0, 0.5)");
}

namespace
{
/// Tileable value noise on an n x n tile: `cells` x `cells` random values in [-1, 1],
/// interpolated with a smoothstep, periodic.
std::vector<float> valueNoise(int n, int cells, std::mt19937_64& rng)
{
  std::uniform_real_distribution<float> uni(-1.0f, 1.0f);
  std::vector<float> g(size_t(cells) * cells);
  for (float& v : g)
    v = uni(rng);
  std::vector<float> out(size_t(n) * n);
  const double step = double(cells) / n;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
    {
      const double gx = x * step, gy = y * step;
      const int x0 = static_cast<int>(gx), y0 = static_cast<int>(gy);
      double tx = gx - x0, ty = gy - y0;
      tx = tx * tx * (3 - 2 * tx);
      ty = ty * ty * (3 - 2 * ty);
      const int x1 = (x0 + 1) % cells, y1 = (y0 + 1) % cells;
      const double a = g[size_t(y0) * cells + x0], b = g[size_t(y0) * cells + x1];
      const double c = g[size_t(y1) * cells + x0], d = g[size_t(y1) * cells + x1];
      out[size_t(y) * n + x] = static_cast<float>((a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty);
    }
  return out;
}
}  // namespace

GroundTexture::GroundTexture(const GroundTextureParams& p, uint64_t seed) : p_(p)
{
  p_.validate();
  std::mt19937_64 rng(seed);
  // Fine: ripples (~0.3 m), clumps (~5 cm), grain (1-2 cm); weights sum to 1.
  const auto ripples = valueNoise(FINE0, 16, rng);
  const auto clumps = valueNoise(FINE0, 128, rng);
  const auto grain = valueNoise(FINE0, 256, rng);
  auto quantise = [](double v) { return static_cast<uint8_t>(std::lround(std::max(-1.0, std::min(1.0, v)) * 127.0 + 128.0)); };
  std::vector<double> fine(size_t(FINE0) * FINE0);
  for (size_t i = 0; i < fine.size(); ++i)
    fine[i] = 0.35 * ripples[i] + 0.35 * clumps[i] + 0.3 * grain[i];
  fine_all_.assign(FINE_MEAN + 1, 128);
  for (size_t i = 0; i < fine.size(); ++i)
    fine_all_[i] = quantise(fine[i]);
  std::vector<double> filtered(size_t(FINE1) * FINE1, 0.0);
  const int r = FINE0 / FINE1;
  for (int y = 0; y < FINE0; ++y)
    for (int x = 0; x < FINE0; ++x)
      filtered[size_t(y / r) * FINE1 + x / r] += fine[size_t(y) * FINE0 + x] / (r * r);
  for (size_t i = 0; i < filtered.size(); ++i)
    fine_all_[FINE1_OFFSET + i] = quantise(filtered[i]);
  const auto broad = valueNoise(COARSE, 32, rng);  // ~4 m patches
  coarse_.resize(broad.size());
  for (size_t i = 0; i < broad.size(); ++i)
    coarse_[i] = quantise(broad[i]);
  for (int v = 0; v < 256; ++v)
  {
    fine_lut_[v] = static_cast<float>(1.0 + p_.fine_contrast * (v - 128) / 127.0);
    coarse_lut_[v] = static_cast<float>(1.0 + p_.coarse_contrast * (v - 128) / 127.0);
  }
}

}  // namespace render
}  // namespace wall_building

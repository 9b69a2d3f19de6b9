/**
 * @file ground_texture.h
 * @brief Procedural sand: seeded, tileable value noise baked into small textures (ROS-free).
 *
 * colour(x, y) = sand * fine(x, y) * coarse(x, y): `fine` is grain and ripples (1 cm texels, a
 * 5.12 m tile, three octaves), `coarse` the large brightness variation (0.5 m texels, a 128 m
 * tile).  Far from the camera the fine texture is replaced by its 4 x 4 box-filtered version, then
 * by its mean, so the horizon does not alias into glitter.
 */
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "wall_building/render/scene.h"

namespace wall_building
{
namespace render
{
struct GroundTextureParams
{
  Colour sand{ 120, 170, 200 };   ///< BGR of the mean sand colour
  double fine_contrast = 0.15;    ///< [-] fine factor within about 1 +- fine_contrast
  double coarse_contrast = 0.12;  ///< [-] coarse factor within about 1 +- coarse_contrast
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

class GroundTexture
{
public:
  GroundTexture(const GroundTextureParams& p, uint64_t seed);

  /// Brightness factor (about 1) of the sand at world (x, y) [m] for a pixel footprint [m].
  inline float factor(double x, double y, double footprint) const
  {
    float f = 1.0f;
    if (footprint < 0.025)
      f = fine0_[lookup(x, y, 100.0, FINE0)];
    else if (footprint < 0.1)
      f = fine1_[lookup(x, y, 25.0, FINE1)];
    return f * coarse_[lookup(x, y, 2.0, COARSE)];
  }
  const Colour& sand() const
  {
    return p_.sand;
  }

  static constexpr int FINE0 = 512;   ///< texels of the fine tile (1 cm)
  static constexpr int FINE1 = 128;   ///< texels of its 4 x 4 filtered version (4 cm)
  static constexpr int COARSE = 256;  ///< texels of the coarse tile (0.5 m)

private:
  /// Texel index of (x, y) in a tile of n x n texels (n a power of 2) at `per_m` texels per metre.
  static inline size_t lookup(double x, double y, double per_m, int n)
  {
    const int64_t ix = static_cast<int64_t>(std::floor(x * per_m)) & (n - 1);
    const int64_t iy = static_cast<int64_t>(std::floor(y * per_m)) & (n - 1);
    return static_cast<size_t>(iy * n + ix);
  }
  GroundTextureParams p_;
  std::vector<float> fine0_, fine1_, coarse_;
};

}  // namespace render
}  // namespace wall_building

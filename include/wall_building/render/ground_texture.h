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

  /// Raw view of the textures for inner loops (plain pointers the compiler can keep in registers).
  struct View
  {
    const uint8_t *fine0_tex, *fine1_tex, *coarse_tex;
    /// Fine texel (0..255, 128 = mean) at world (x, y) [m] for a pixel footprint [m].
    inline uint8_t fine(float x, float y, float footprint) const
    {
      if (footprint < FOOTPRINT0)
        return fine0_tex[lookup(x, y, 100.0f, FINE0)];
      if (footprint < FOOTPRINT1)
        return fine1_tex[lookup(x, y, 25.0f, FINE1)];
      return 128;
    }
    /// Coarse texel (0..255, 128 = mean) at world (x, y) [m].
    inline uint8_t coarse(float x, float y) const
    {
      return coarse_tex[lookup(x, y, 2.0f, COARSE)];
    }
  };
  /// Usable for |x|, |y| < 1e6 m.
  View view() const
  {
    return View{ fine_all_.data(), fine_all_.data() + FINE1_OFFSET, coarse_.data() };
  }
  /// Both fine levels and a mean texel in one array: level 0 at 0 (FINE0 x FINE0, 1 cm texels),
  /// level 1 at FINE1_OFFSET (FINE1 x FINE1, 4 cm), the mean texel (128) at FINE_MEAN.
  const uint8_t* fineAll() const
  {
    return fine_all_.data();
  }
  const uint8_t* coarseTexels() const
  {
    return coarse_.data();
  }
  /// Brightness factors of texels.
  float fineFactor(uint8_t v) const
  {
    return fine_lut_[v];
  }
  float coarseFactor(uint8_t v) const
  {
    return coarse_lut_[v];
  }
  /// Brightness factor (about 1) of the sand at world (x, y) [m] for a pixel footprint [m].
  float factor(float x, float y, float footprint) const
  {
    const View v = view();
    return fine_lut_[v.fine(x, y, footprint)] * coarse_lut_[v.coarse(x, y)];
  }
  const Colour& sand() const
  {
    return p_.sand;
  }

  /// Texel index of (x, y) in a tile of n x n texels (n a power of 2) at `per_m` texels per
  /// metre; |x|, |y| * per_m must fit an int.
  static inline size_t lookup(float x, float y, float per_m, int n)
  {
    const float sx = x * per_m, sy = y * per_m;
    int ix = static_cast<int>(sx), iy = static_cast<int>(sy);
    ix -= sx < ix;  // floor
    iy -= sy < iy;
    return static_cast<size_t>(iy & (n - 1)) * n + static_cast<size_t>(ix & (n - 1));
  }
  static constexpr int FINE0 = 512;   ///< texels of the fine tile (1 cm)
  static constexpr int FINE1 = 128;   ///< texels of its 4 x 4 filtered version (4 cm)
  static constexpr int COARSE = 256;  ///< texels of the coarse tile (0.5 m)
  static constexpr int FINE1_OFFSET = FINE0 * FINE0;
  static constexpr int FINE_MEAN = FINE1_OFFSET + FINE1 * FINE1;
  static constexpr float FOOTPRINT0 = 0.025f;  ///< [m] pixel footprints below this use level 0
  static constexpr float FOOTPRINT1 = 0.1f;    ///< [m] below this level 1, above the mean

private:
  GroundTextureParams p_;
  std::vector<uint8_t> fine_all_, coarse_;  ///< noise in [-1, 1] as 0..255 (128 = 0)
  float fine_lut_[256], coarse_lut_[256];         ///< texel -> brightness factor
};

}  // namespace render
}  // namespace wall_building

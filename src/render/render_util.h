/**
 * @file render_util.h
 * @brief Small helpers shared by the renderer sources (private to src/render).
 */
#pragma once

#include <cstdint>
#include <limits>

namespace wall_building
{
namespace render
{
constexpr float INF = std::numeric_limits<float>::infinity();
constexpr double DEG = 3.14159265358979323846 / 180.0;  ///< [rad] per degree

/// Rounds and clamps a colour channel to [0, 255].
inline uint8_t sat(float v)
{
  return v <= 0.0f ? 0 : (v >= 255.0f ? 255 : static_cast<uint8_t>(v + 0.5f));
}

}  // namespace render
}  // namespace wall_building

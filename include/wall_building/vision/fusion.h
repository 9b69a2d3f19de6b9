/**
 * @file fusion.h
 * @brief Fusion of colour and depth brick detections (paper Sec. 6.1): a weighted average, the
 *        weights given by the outline seen (1 whole contour, 0.5 three perpendicular lines, 0.25
 *        two).
 */
#pragma once

#include <vector>

#include "wall_building/vision/types.h"

namespace wall_building
{
namespace vision
{
struct FusionParams
{
  double match_distance = 0.25;  ///< [m] colour and depth detections closer than this are one brick
};

/// Every colour detection, fused with its nearest depth detection of the same (or unknown) type
/// when one is within match_distance (source FUSED, weight min(1, sum)); depth detections of a
/// known type without a colour partner are kept (source DEPTH).
std::vector<Detection> fuseBricks(const std::vector<Detection>& colour, const std::vector<Detection>& depth,
                                  const FusionParams& p);

}  // namespace vision
}  // namespace wall_building

/**
 * @file depth_detectors.h
 * @brief Depth-image detectors over the reduced image: walls (paper Alg. 1, Sec. 5.2) and bricks
 *        (Sec. 6.1: altitude threshold 0.15 m, the same contour and line steps).
 */
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "wall_building/vision/depth.h"
#include "wall_building/vision/shapes.h"
#include "wall_building/vision/types.h"

namespace wall_building
{
namespace vision
{
/// One depth image after eq. (5) and the ground estimate.
struct DepthFrame
{
  cv::Mat reduced;   ///< CV_32FC1 [m], 0 = invalid (106 x 60)
  cv::Mat z;         ///< CV_32FC1 world altitude [m], NaN = invalid
  GroundEstimate ground;
  Eigen::Isometry3d world_T_cam = Eigen::Isometry3d::Identity();
};

/// Reduction + eq. (5) + ground.  `mask_reduced` (CV_8UC1 of the reduced size, 0 = drop) removes
/// pixels (the carried brick and legs, Sec. 7.1).  False when no ground was found.
bool prepareDepth(const ReducedGeometry& geo, const GroundParams& gp, const cv::Mat& depth,
                  const Eigen::Isometry3d& world_T_cam, double altimeter, const cv::Mat* mask_reduced, DepthFrame& f);

/// Eq. (5) + ground on `f.reduced` already filled (and masked) by the caller.
bool prepareReduced(const ReducedGeometry& geo, const GroundParams& gp, const Eigen::Isometry3d& world_T_cam,
                    double altimeter, DepthFrame& f);

/// A connected region of pixels above a height threshold.
struct Region
{
  std::vector<cv::Point> contour;   ///< reduced pixels
  std::vector<uint8_t> at_border;   ///< per contour point: on the image border or next to invalid depth
  double top_z = 0;                 ///< [m] world: median altitude of the contour pixels
};

/// Pixels more than `above` [m] and at most `max_above` [m] above the ground, opened with an
/// open_px square (removes isolated noise; 1 = none), closed with a close_px square, their
/// external contours.  Contour points next to invalid or too high pixels are `at_border`.
/// `binary` (optional) receives the mask.
void extractRegions(const DepthFrame& f, double above, int close_px, std::vector<Region>& out, cv::Mat* binary = nullptr,
                    int open_px = 1, double max_above = INFINITY);

/// World points (x, y) of the runs of non-border contour points on the plane z = plane_z.
void regionRuns(const ReducedGeometry& geo, const DepthFrame& f, const Region& r, double plane_z,
                std::vector<std::vector<cv::Point2f>>& runs, bool& closed);

struct WallParams
{
  double above_ground = 1.0;   ///< [m] threshold (Sec. 5.2)
  int open_px = 3;             ///< [px] opening kernel (reduced image): ground noise at 4.5 m
  int close_px = 3;            ///< [px] closing kernel (reduced image)
  double poly_eps = 0.06;      ///< [m] approxPolyDP tolerance
  double min_line = 0.4;       ///< [m] shortest line used
  PairParams pair;             ///< parallel pair test (Alg. 1, Fig. 8)
  double min_height = 1.0;     ///< [m] accepted wall top heights above ground (Sec. 5.4)
  double max_height = 2.3;     ///< [m]
  double nms_distance = 0.6;   ///< [m] duplicates of one segment are merged
  double merge_gap = 1.0;      ///< [m] collinear pieces this far apart are one wall (occlusions)
  double merge_across = 0.15;  ///< [m] largest offset across the line between joined pieces
  double extent_step = 0.05;   ///< [m] step of the walk along a wall's top measuring its extent (0: off)
  int extent_ground_px = 2;    ///< ground samples in a row that end the wall
};

/// Alg. 1: wall segments (type WALL, position = top centre, heading, visible length).
void detectWalls(const ReducedGeometry& geo, const DepthFrame& f, const WallParams& p, std::vector<Detection>& out,
                 cv::Mat* binary = nullptr);

struct DepthBrickParams
{
  double above_ground = 0.15;  ///< [m] threshold (Sec. 6.1)
  int open_px = 3;             ///< [px] opening: isolated noisy ground pixels (min-reduction bias)
  int close_px = 3;            ///< [px]
  double poly_eps = 0.02;      ///< [m]
  double min_line = 0.06;      ///< [m]
  double size_tol = 0.06;      ///< [m] outline sizes
  double perp_tol = 0.25;      ///< [rad]
  double min_height = 0.1;     ///< [m] brick tops above ground (one brick on the ground: 0.2)
  double max_height = 0.4;     ///< [m]
};

/// Bricks in the depth image.  `type` = a brick type: only that length (U and corner outlines
/// allowed); TYPE_UNKNOWN: whole outlines of any type.
void detectDepthBricks(const ReducedGeometry& geo, const DepthFrame& f, const DepthBrickParams& p, uint8_t type,
                       std::vector<Detection>& out, cv::Mat* binary = nullptr);

}  // namespace vision
}  // namespace wall_building

/**
 * @file shapes.h
 * @brief Line geometry shared by the depth and colour detectors: contours to world points, polygon
 *        segments (approxPolyDP), the parallel-pair test of Alg. 1 with the minimal rectangle of
 *        Fig. 8, and brick outlines from a whole hull, a U (Alg. 2) or a corner (Sec. 6.1).
 */
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "wall_building/vision/types.h"

namespace wall_building
{
namespace vision
{
/// Indices of `flags == false` points of a closed contour in runs of consecutive points (a run may
/// wrap around the contour's start).  All false: one run, `closed` set.
std::vector<std::vector<int>> interiorRuns(const std::vector<uint8_t>& at_border, bool& closed);

/// Segments of length >= min_len of the polygon approxPolyDP(pts, eps) [m].
void polySegments(const std::vector<cv::Point2f>& pts, bool closed, double eps, double min_len,
                  std::vector<Segment>& out);

struct PairParams
{
  double max_angle = 0.15;     ///< [rad] |l1 x l2| threshold (thr_1 of Alg. 1)
  double min_width = 0.25;     ///< [m] wall width window (Sec. 5.2: 0.25-0.40 m)
  double max_width = 0.40;     ///< [m]
  double length_ratio = 0.8;   ///< Fig. 8: rectangle length < ratio * (|l1| + |l2|)
};

struct ParallelPair
{
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double heading = 0;  ///< [rad] [0, pi)
  double length = 0;   ///< [m] of the minimal rectangle
  double width = 0;    ///< [m]
};

/// Alg. 1 with the Fig. 8 rectangle test: l1 and l2 nearly parallel, each endpoint at the wall
/// width from the other line, and the minimal rectangle of the four endpoints shorter than
/// length_ratio (|l1| + |l2|) and as wide as the wall.
bool parallelPair(const Segment& l1, const Segment& l2, const PairParams& p, ParallelPair& out);

/// Minimal rectangle of a hull (>= 3 points) as centre, length >= width [m] and the heading of the
/// long side [rad, mod pi]; false for fewer than 3 points.
bool orientedRectangle(const std::vector<cv::Point2f>& hull, Eigen::Vector2d& centre, double& length,
                       double& width, double& heading);

/// Brick of length L and width W from a whole convex hull (minimal rectangle within `tol` [m]).
bool rectangleOutline(const std::vector<cv::Point2f>& hull, double L, double W, double tol, Eigen::Vector2d& centre,
                      double& heading, cv::Size2f* size = nullptr);

/// Brick of length L, width W from border-cut outline segments: a U (two parallel lines joined by
/// a perpendicular base of W or L, Alg. 2) or, if `allow_corner`, two perpendicular lines meeting
/// at a corner (the longer one > W + tol, the long side).  The centre is placed at the right
/// distance from the base (U) or from the corner.
bool partialOutline(const std::vector<Segment>& segs, double L, double W, double tol, double perp_tol,
                    bool allow_corner, Eigen::Vector2d& centre, double& heading, Outline& kind);

/// Sec. 6.1 fusion weight of an outline.
inline double outlineWeight(Outline o)
{
  return o == Outline::WHOLE ? 1.0 : o == Outline::U_SHAPE ? 0.5 : 0.25;
}

}  // namespace vision
}  // namespace wall_building

/**
 * @file types.h
 * @brief Types shared by the ROS-free detection core (paper Sec. 5.2, 5.3, 6.1, 7.1).
 *
 * Frames: `world` (x east, y north, z up) [m]; camera optical frames (x right, y down, z forward).
 * Object types and sources have the numeric values of msg/Detection.msg (checked in the nodelet).
 */
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace wall_building
{
namespace vision
{
/// Detection.msg type values (= Body.msg TYPE_*).
enum ObjectType : uint8_t
{
  TYPE_UNKNOWN = 0,
  TYPE_RED = 1,
  TYPE_GREEN = 2,
  TYPE_BLUE = 3,
  TYPE_ORANGE = 4,
  TYPE_WALL = 10,
};

/// Detection.msg source values.
enum Source : uint8_t
{
  SOURCE_COLOUR = 0,
  SOURCE_DEPTH = 1,
  SOURCE_FUSED = 2,
};

/// How much of a brick outline a detection saw (paper Sec. 6.1 fusion weights).
enum class Outline : uint8_t
{
  WHOLE = 0,   ///< whole contour: weight 1
  U_SHAPE = 1, ///< three perpendicular lines: weight 0.5
  CORNER = 2,  ///< two perpendicular lines: weight 0.25
};

/// One detected object in the world frame.
struct Detection
{
  uint8_t type = TYPE_UNKNOWN;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m] brick centre / wall top centre
  double heading = 0;   ///< [rad] in [0, pi): objects are symmetric
  double length = 0;    ///< [m] wall: visible length; brick: its type's length (0 unknown)
  double weight = 1;    ///< quality 0..1
  uint8_t source = SOURCE_COLOUR;
};

/// A line segment in the world x-y plane [m].
struct Segment
{
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  double length() const
  {
    return (b - a).norm();
  }
  Eigen::Vector2d dir() const
  {
    const double n = length();
    return n > 0 ? Eigen::Vector2d((b - a) / n) : Eigen::Vector2d::UnitX();
  }
  Eigen::Vector2d mid() const
  {
    return 0.5 * (a + b);
  }
};

/// Brick dimensions by type [m] (src/wall_building/arena/constants.py BRICK_TYPES).
double brickLength(uint8_t type);
constexpr double BRICK_WIDTH = 0.20;   ///< [m]
constexpr double BRICK_HEIGHT = 0.20;  ///< [m]

/// Angle wrapped to [0, pi) (symmetric objects).
double wrapHalf(double a);
/// |a - b| modulo pi, in [0, pi/2].
double halfAngleDiff(double a, double b);
/// a wrapped to (-pi, pi].
double wrapPi(double a);

}  // namespace vision
}  // namespace wall_building

/**
 * @file scene.h
 * @brief ROS-free scene of the simulated cameras: oriented boxes with a material, the ground plane
 *        z = 0 with flat markings (the take-off rectangle), built from the simulator's body list.
 *
 * Frames: `world` (x east, y north, z up) [m]; body frame FLU.  Colours are BGR in [0, 255]
 * before shading.  Body types mirror msg/Body.msg (checked by a static_assert in the nodelets).
 */
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace wall_building
{
namespace render
{
/// Body types of msg/Body.msg (same numeric values).
enum class BodyType : uint8_t
{
  UAV = 0,
  BRICK_RED = 1,
  BRICK_GREEN = 2,
  BRICK_BLUE = 3,
  BRICK_ORANGE = 4,
  UAV_WALL = 10,
  UAV_WALL_WING = 11,
  UGV_WALL = 12,
  TAKEOFF_AREA = 13,
  BORDER = 14,
};

/// One body of /sim/world_state without ROS types: an oriented box.
struct Body
{
  std::string name;
  uint8_t type = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< box centre, world [m] (UAV: body frame origin)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< box -> world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< full extents along the box x, y, z [m]
};

/// BGR colour, each channel in [0, 255].
struct Colour
{
  float b = 0, g = 0, r = 0;
};

/// What a box is made of.
enum class Material : uint8_t
{
  OPAQUE = 0,
  TRANSPARENT = 1,  ///< acrylic: seen by depth only part of the time, tints the colour image
};

/// An oriented box of the scene.
struct Box
{
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       ///< world [m]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< box -> world
  Eigen::Vector3d half = Eigen::Vector3d::Zero();          ///< half extents [m], all > 0
  Colour colour;
  Material material = Material::OPAQUE;
  /// Rigid with the cameras (the own UAV's legs and gripper): the fish-eye caches its image.
  bool self = false;
};

/// A flat rectangle painted on the ground (z = 0).
struct GroundMarking
{
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< world [m]
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();   ///< unit direction of the first side
  Eigen::Vector2d half = Eigen::Vector2d::Zero();    ///< half extents along axis and across [m]
  Colour colour;
};

/// Everything a camera sees: boxes, the ground plane z = 0 (if `ground`), markings on it.
struct Scene
{
  std::vector<Box> boxes;
  std::vector<GroundMarking> markings;
  bool ground = true;
};

/// A white plate on a brick's top face: offset along the brick length from its centre, plate
/// length along the brick and width across it [m].
struct Plate
{
  double offset, length, width;
};

/// Plates of a brick type (MBZIRC 2020 rules, src/wall_building/arena/constants.py); empty for
/// non-brick types.
std::vector<Plate> brickPlates(BodyType type);
constexpr double PLATE_THICKNESS = 0.006;  ///< [m]

/// Appearance and the UAV model: every colour and dimension the scene builder uses.
struct SceneConfig
{
  Colour brick_red{ 30, 30, 200 }, brick_green{ 40, 170, 40 }, brick_blue{ 200, 110, 30 },
      brick_orange{ 20, 120, 230 };
  Colour plate{ 245, 245, 245 }, uav_wall{ 140, 140, 140 }, ugv_wall{ 95, 105, 115 },
      takeoff{ 240, 240, 240 }, uav_body{ 35, 35, 35 }, uav_leg{ 50, 50, 50 }, wing{ 200, 190, 170 };
  /// UAV model in the body frame (FLU) [m]: legs from `leg_tops[i]` to `feet[i]`.
  std::vector<Eigen::Vector3d> leg_tops, feet;
  double leg_width = 0.015;                 ///< [m] square cross-section of a leg
  bool gripper = true;                      ///< render the gripper rod and magnets
  Eigen::Vector3d gripper_face{ 0, 0, -0.32 };  ///< magnet face centre, body frame [m]
  Eigen::Vector2d magnet_size{ 0.10, 0.06 };    ///< magnet footprint (x, y) [m]
  double magnet_height = 0.02;              ///< [m]
  double rod_width = 0.02;                  ///< [m]
  double rod_top = -0.05;                   ///< body z of the rod's top [m]
  /// Other UAVs: frame plate (size), two arms along the diagonals (length, width, height).
  Eigen::Vector3d frame_size{ 0.25, 0.25, 0.08 };
  Eigen::Vector3d arm_size{ 0.65, 0.03, 0.03 };
};

/// Builds the scene seen by the cameras of UAV `self_name`: every body of `bodies` (bricks with
/// their plates, wall blocks, transparent wings, UGV walls, other UAVs as frame + arms + legs +
/// gripper, the take-off area as a ground marking; BORDER bodies, the net, are not drawn) and, of
/// the UAV `self_name` itself, only what its cameras see of it: the landing legs and the gripper
/// (a carried brick is an ordinary body of the list).  Bodies with a non-positive size are skipped.
Scene buildScene(const std::vector<Body>& bodies, const std::string& self_name, const SceneConfig& cfg);

/// Adds the legs and gripper of a UAV with body pose `world_T_body`; `others` adds frame and
/// arms, else (the cameras' own UAV) the boxes are marked `self`.
void addUavModel(const Eigen::Isometry3d& world_T_body, const SceneConfig& cfg, bool others,
                 std::vector<Box>& out);

/// A box of cross-section `width` x `width` from point `a` to point `b` (world) [m].
Box segmentBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width, const Colour& c);

/// Rotation R = Rz(yaw) Ry(pitch) Rx(roll) (tf / URDF convention).
Eigen::Matrix3d matrixFromRpy(double roll, double pitch, double yaw);

/// True when world point `p` lies inside the box (on the boundary counts as inside).
bool insideBox(const Box& box, const Eigen::Vector3d& p, double margin = 0.0);

}  // namespace render
}  // namespace wall_building

#include "wall_building/render/scene.h"

#include <cmath>

namespace wall_building
{
namespace render
{
std::vector<Plate> brickPlates(BodyType type)
{
  switch (type)
  {
    case BodyType::BRICK_RED:
      return { { 0.0, 0.20, 0.15 } };
    case BodyType::BRICK_GREEN:
    case BodyType::BRICK_BLUE:
      return { { 0.0, 0.30, 0.15 } };
    case BodyType::BRICK_ORANGE:
      return { { -0.805, 0.19, 0.15 }, { 0.0, 0.19, 0.15 }, { 0.805, 0.19, 0.15 } };
    default:
      return {};
  }
}

Eigen::Matrix3d matrixFromRpy(double roll, double pitch, double yaw)
{
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool insideBox(const Box& box, const Eigen::Vector3d& p, double margin)
{
  const Eigen::Vector3d q = box.rotation.transpose() * (p - box.centre);
  return (q.array().abs() <= box.half.array() + margin).all();
}

Box segmentBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width, const Colour& c)
{
  Box box;
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  const Eigen::Vector3d x = len > 1e-9 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d helper = std::abs(x.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = helper.cross(x).normalized();
  box.rotation.col(0) = x;
  box.rotation.col(1) = y;
  box.rotation.col(2) = x.cross(y);
  box.centre = 0.5 * (a + b);
  box.half = Eigen::Vector3d(0.5 * std::max(len, width), 0.5 * width, 0.5 * width);
  box.colour = c;
  return box;
}

namespace
{
Box bodyBox(const Eigen::Isometry3d& world_T_body, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
            const Colour& c)
{
  Box b;
  b.centre = world_T_body * centre;
  b.rotation = world_T_body.linear();
  b.half = 0.5 * size;
  b.colour = c;
  return b;
}

const Colour* brickColour(BodyType t, const SceneConfig& cfg)
{
  switch (t)
  {
    case BodyType::BRICK_RED:
      return &cfg.brick_red;
    case BodyType::BRICK_GREEN:
      return &cfg.brick_green;
    case BodyType::BRICK_BLUE:
      return &cfg.brick_blue;
    case BodyType::BRICK_ORANGE:
      return &cfg.brick_orange;
    default:
      return nullptr;
  }
}
}  // namespace

void addUavModel(const Eigen::Isometry3d& world_T_body, const SceneConfig& cfg, bool others, std::vector<Box>& out)
{
  const size_t first = out.size();
  const size_t n = std::min(cfg.leg_tops.size(), cfg.feet.size());
  for (size_t i = 0; i < n; ++i)
  {
    // Built in the body frame, then moved: a leg's roll about its own axis must not depend on
    // the UAV's attitude (the cameras' view of it is fixed).
    Box leg = segmentBox(cfg.leg_tops[i], cfg.feet[i], cfg.leg_width, cfg.uav_leg);
    leg.centre = world_T_body * leg.centre;
    leg.rotation = world_T_body.linear() * leg.rotation;
    out.push_back(leg);
  }
  if (cfg.gripper)
  {
    const Eigen::Vector3d& f = cfg.gripper_face;
    const double rod_bottom = f.z() + cfg.magnet_height;
    if (cfg.rod_top > rod_bottom)
      out.push_back(bodyBox(world_T_body, Eigen::Vector3d(f.x(), f.y(), 0.5 * (cfg.rod_top + rod_bottom)),
                            Eigen::Vector3d(cfg.rod_width, cfg.rod_width, cfg.rod_top - rod_bottom), cfg.uav_leg));
    out.push_back(bodyBox(world_T_body, Eigen::Vector3d(f.x(), f.y(), f.z() + 0.5 * cfg.magnet_height),
                          Eigen::Vector3d(cfg.magnet_size.x(), cfg.magnet_size.y(), cfg.magnet_height), cfg.uav_leg));
  }
  if (others)
  {
    out.push_back(bodyBox(world_T_body, Eigen::Vector3d::Zero(), cfg.frame_size, cfg.uav_body));
    for (const double yaw : { M_PI / 4, -M_PI / 4 })
    {
      Box arm = bodyBox(world_T_body, Eigen::Vector3d::Zero(), cfg.arm_size, cfg.uav_body);
      arm.rotation = world_T_body.linear() * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      out.push_back(arm);
    }
  }
  if (!others)
    for (size_t i = first; i < out.size(); ++i)
      out[i].self = true;
}

Scene buildScene(const std::vector<Body>& bodies, const std::string& self_name, const SceneConfig& cfg)
{
  Scene scene;
  scene.boxes.reserve(2 * bodies.size() + 16);
  for (const Body& body : bodies)
  {
    if (!(body.size.array() > 0).all() || !body.size.allFinite() || !body.position.allFinite() ||
        !body.orientation.coeffs().allFinite())
      continue;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = body.orientation.normalized().toRotationMatrix();
    pose.translation() = body.position;
    const auto type = static_cast<BodyType>(body.type);
    if (type == BodyType::UAV)
    {
      addUavModel(pose, cfg, body.name != self_name, scene.boxes);
      continue;
    }
    if (type == BodyType::TAKEOFF_AREA)
    {
      GroundMarking m;
      m.centre = body.position.head<2>();
      const Eigen::Vector2d ax = pose.linear().col(0).head<2>();
      m.axis = ax.norm() > 1e-9 ? Eigen::Vector2d(ax.normalized()) : Eigen::Vector2d::UnitX();
      m.half = 0.5 * body.size.head<2>();
      m.colour = cfg.takeoff;
      scene.markings.push_back(m);
      continue;
    }
    if (type == BodyType::BORDER)
      continue;
    Box box = bodyBox(pose, Eigen::Vector3d::Zero(), body.size, cfg.uav_wall);
    if (const Colour* c = brickColour(type, cfg))
    {
      box.colour = *c;
      scene.boxes.push_back(box);
      for (const Plate& p : brickPlates(type))
        scene.boxes.push_back(bodyBox(pose,
                                      Eigen::Vector3d(p.offset, 0.0, 0.5 * (body.size.z() + PLATE_THICKNESS)),
                                      Eigen::Vector3d(p.length, p.width, PLATE_THICKNESS), cfg.plate));
      continue;
    }
    if (type == BodyType::UAV_WALL_WING)
    {
      box.colour = cfg.wing;
      box.material = Material::TRANSPARENT;
    }
    else if (type == BodyType::UGV_WALL)
      box.colour = cfg.ugv_wall;
    scene.boxes.push_back(box);
  }
  return scene;
}

}  // namespace render
}  // namespace wall_building

/**
 * @file ros_params.h
 * @brief Parameter reading for the nodelets: every getter throws std::runtime_error naming the
 *        parameter when it is missing or has the wrong type/size, so onInit can refuse to start.
 */
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ros/node_handle.h>

#include "wall_building/render/scene.h"

namespace wall_building
{
namespace params
{
inline std::string full(const ros::NodeHandle& nh, const std::string& name)
{
  return nh.resolveName(name);
}

/// Required parameter.
template <class T>
T get(const ros::NodeHandle& nh, const std::string& name)
{
  T v;
  if (!nh.getParam(name, v))
    throw std::runtime_error("parameter " + full(nh, name) + " is missing or has the wrong type");
  return v;
}

/// Optional parameter with a default.
template <class T>
T get(const ros::NodeHandle& nh, const std::string& name, const T& def)
{
  if (!nh.hasParam(name))
    return def;
  return get<T>(nh, name);
}

/// Required number in [lo, hi].
inline double range(const ros::NodeHandle& nh, const std::string& name, double lo, double hi)
{
  const double v = get<double>(nh, name);
  if (!(v >= lo && v <= hi))
    throw std::runtime_error("parameter " + full(nh, name) + " = " + std::to_string(v) + " not in [" +
                             std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

/// Required list of numbers, of length n (n = 0: any length).
inline std::vector<double> vector(const ros::NodeHandle& nh, const std::string& name, size_t n = 0)
{
  const auto v = get<std::vector<double>>(nh, name);
  if (n && v.size() != n)
    throw std::runtime_error("parameter " + full(nh, name) + " needs " + std::to_string(n) + " numbers");
  return v;
}

inline Eigen::Vector3d vec3(const ros::NodeHandle& nh, const std::string& name)
{
  const auto v = vector(nh, name, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// [B, G, R] in [0, 255].
inline render::Colour colour(const ros::NodeHandle& nh, const std::string& name)
{
  const auto v = vector(nh, name, 3);
  for (double c : v)
    if (!(c >= 0 && c <= 255))
      throw std::runtime_error("parameter " + full(nh, name) + ": [B, G, R] channels must be in [0, 255]");
  return render::Colour{ float(v[0]), float(v[1]), float(v[2]) };
}

/// List of 3-vectors, e.g. [[x, y, z], ...].
inline std::vector<Eigen::Vector3d> points(const ros::NodeHandle& nh, const std::string& name)
{
  XmlRpc::XmlRpcValue x;
  if (!nh.getParam(name, x) || x.getType() != XmlRpc::XmlRpcValue::TypeArray)
    throw std::runtime_error("parameter " + full(nh, name) + " must be a list of [x, y, z]");
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < x.size(); ++i)
  {
    if (x[i].getType() != XmlRpc::XmlRpcValue::TypeArray || x[i].size() != 3)
      throw std::runtime_error("parameter " + full(nh, name) + ": entry " + std::to_string(i) + " is not [x, y, z]");
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k)
    {
      const auto t = x[i][k].getType();
      if (t == XmlRpc::XmlRpcValue::TypeDouble)
        p(k) = static_cast<double>(x[i][k]);
      else if (t == XmlRpc::XmlRpcValue::TypeInt)
        p(k) = static_cast<int>(x[i][k]);
      else
        throw std::runtime_error("parameter " + full(nh, name) + ": entry " + std::to_string(i) + " is not numeric");
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace params
}  // namespace wall_building

#include "sim_camera_base.h"

#include <cmath>
#include <vector>

#include <wall_building/Body.h>
#include <wall_building/LockstepAck.h>

#include "ros_params.h"

namespace wall_building
{
// The core's body types must be those of msg/Body.msg.
static_assert(Body::TYPE_UAV == uint8_t(render::BodyType::UAV) &&
                  Body::TYPE_BRICK_RED == uint8_t(render::BodyType::BRICK_RED) &&
                  Body::TYPE_BRICK_GREEN == uint8_t(render::BodyType::BRICK_GREEN) &&
                  Body::TYPE_BRICK_BLUE == uint8_t(render::BodyType::BRICK_BLUE) &&
                  Body::TYPE_BRICK_ORANGE == uint8_t(render::BodyType::BRICK_ORANGE) &&
                  Body::TYPE_UAV_WALL == uint8_t(render::BodyType::UAV_WALL) &&
                  Body::TYPE_UAV_WALL_WING == uint8_t(render::BodyType::UAV_WALL_WING) &&
                  Body::TYPE_UGV_WALL == uint8_t(render::BodyType::UGV_WALL) &&
                  Body::TYPE_TAKEOFF_AREA == uint8_t(render::BodyType::TAKEOFF_AREA) &&
                  Body::TYPE_BORDER == uint8_t(render::BodyType::BORDER),
              "render::BodyType differs from msg/Body.msg");

uint64_t fnv1a(const std::string& s)
{
  uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : s)
  {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

namespace
{
Eigen::Isometry3d poseOf(const geometry_msgs::Pose& p)
{
  Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  q = q.norm() > 1e-9 ? q.normalized() : Eigen::Quaterniond::Identity();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}
}  // namespace

void SimCameraBase::onInit()
{
  nh_ = getNodeHandle();
  ros::NodeHandle pnh = getPrivateNodeHandle();
  try
  {
    loadCommon(pnh);
    pub_ack_ = nh_.advertise<LockstepAck>("sim/lockstep/ack", 10);  // before any subscriber can connect
    initCamera(nh_, pnh);
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("%s: cannot start: %s", getName().c_str(), e.what());
    throw;
  }
  NODELET_INFO("%s: %s camera of %s, frame %s, %.1f Hz, seed %llu, lockstep %s", getName().c_str(), section_.c_str(),
               uav_name_.c_str(), frame_id_.c_str(), 1.0 / period_, static_cast<unsigned long long>(seed_),
               lockstep_ ? "on" : "off");
}

void SimCameraBase::loadCommon(ros::NodeHandle& pnh)
{
  uav_name_ = params::get<std::string>(pnh, "uav_name");
  if (uav_name_.empty())
    throw std::runtime_error("parameter ~uav_name must not be empty");
  lockstep_ = params::get<bool>(pnh, "lockstep", true);
  lag_periods_ = params::get<double>(pnh, "lockstep_lag", 3.0);
  if (!(lag_periods_ >= 1.2 && lag_periods_ <= 50.0))
    throw std::runtime_error("parameter ~lockstep_lag = " + std::to_string(lag_periods_) +
                             " frame periods not in [1.2, 50]");
  const int seed = params::get<int>(pnh, "seed", 0);
  seed_ = fnv1a(uav_name_ + "/" + section_) ^ (uint64_t(uint32_t(seed)) * 0x9E3779B97F4A7C15ULL);
  const ros::NodeHandle cam(pnh, section_);
  period_ = 1.0 / params::range(cam, "rate", 0.1, 200.0);
  const std::string mount = params::get<std::string>(cam, "mount");
  frame_id_ = uav_name_ + "/" + mount;

  const ros::NodeHandle frames(pnh, "uav_frames");
  const ros::NodeHandle m(frames, "frames/" + mount);
  const Eigen::Vector3d xyz = params::vec3(m, "xyz"), rpy = params::vec3(m, "rpy");
  body_T_cam_ = Eigen::Isometry3d::Identity();
  body_T_cam_.linear() = render::matrixFromRpy(rpy.x(), rpy.y(), rpy.z());
  body_T_cam_.translation() = xyz;

  // Appearance: every colour by name (one reader for the whole list).
  const ros::NodeHandle colours(pnh, "scene/colours");
  render::SceneConfig& s = scene_cfg_;
  const std::pair<const char*, render::Colour*> table[] = {
    { "brick_red", &s.brick_red }, { "brick_green", &s.brick_green }, { "brick_blue", &s.brick_blue },
    { "brick_orange", &s.brick_orange }, { "plate", &s.plate }, { "uav_wall", &s.uav_wall },
    { "ugv_wall", &s.ugv_wall }, { "takeoff", &s.takeoff }, { "uav_body", &s.uav_body },
    { "uav_leg", &s.uav_leg }, { "wing", &s.wing },
  };
  for (const auto& entry : table)
    *entry.second = params::colour(colours, entry.first);

  const ros::NodeHandle uav(pnh, "scene/uav_model");
  s.feet = params::points(frames, "landing_gear/feet");
  s.leg_tops = params::points(uav, "leg_tops");
  if (s.leg_tops.size() != s.feet.size())
    throw std::runtime_error("~scene/uav_model/leg_tops needs one point per foot of ~uav_frames/landing_gear/feet");
  s.leg_width = params::range(uav, "leg_width", 0.001, 0.2);
  s.gripper = params::get<bool>(uav, "gripper");
  s.gripper_face = params::vec3(frames, "frames/gripper/xyz");
  const auto mag = params::vector(frames, "gripper/magnet_size", 2);
  s.magnet_size = Eigen::Vector2d(mag[0], mag[1]);
  s.magnet_height = params::range(uav, "magnet_height", 0.001, 0.2);
  s.rod_width = params::range(uav, "rod_width", 0.001, 0.2);
  s.rod_top = params::get<double>(uav, "rod_top");
  s.frame_size = params::vec3(uav, "frame_size");
  s.arm_size = params::vec3(uav, "arm_size");
  if (!(s.frame_size.array() > 0).all() || !(s.arm_size.array() > 0).all())
    throw std::runtime_error("~scene/uav_model/frame_size and arm_size must be > 0");
}

void SimCameraBase::advertise(ros::NodeHandle& nh, const std::string& image_topic, const std::string& info_topic)
{
  {
    // A connect callback may run on a worker thread before advertise() returns: it waits here and
    // then sees the publisher; one explicit check afterwards catches what it could not.
    std::lock_guard<std::recursive_mutex> lock(pub_mutex_);
    it_ = std::make_unique<image_transport::ImageTransport>(nh);
    auto cb = [this](const image_transport::SingleSubscriberPublisher&) { onSubscribers(); };
    pub_image_ = it_->advertise(image_topic, 5, cb, cb);
    pub_info_ = nh.advertise<sensor_msgs::CameraInfo>(info_topic, 5);
  }
  onSubscribers();
}

void SimCameraBase::onSubscribers()
{
  uint32_t n = 0;
  {
    std::lock_guard<std::recursive_mutex> lock(pub_mutex_);
    if (pub_image_)
      n = pub_image_.getNumSubscribers();
  }
  subscribersChanged(n);
}

sensor_msgs::ImagePtr SimCameraBase::newImage(const sensor_msgs::CameraInfo& info, const ros::Time& stamp,
                                              const std::string& encoding, int cv_type,
                                              size_t bytes_per_pixel, cv::Mat& view) const
{
  auto img = boost::make_shared<sensor_msgs::Image>();
  img->header.stamp = stamp;
  img->header.frame_id = frame_id_;
  img->height = info.height;
  img->width = info.width;
  img->encoding = encoding;
  img->is_bigendian = 0;
  img->step = static_cast<uint32_t>(img->width * bytes_per_pixel);
  img->data.resize(size_t(img->step) * img->height);
  view = cv::Mat(img->height, img->width, cv_type, img->data.data(), img->step);
  return img;
}

void SimCameraBase::publish(const sensor_msgs::ImagePtr& image, const sensor_msgs::CameraInfo& info)
{
  auto stamped = boost::make_shared<sensor_msgs::CameraInfo>(info);
  stamped->header.stamp = image->header.stamp;
  pub_image_.publish(image);
  pub_info_.publish(stamped);
}

void SimCameraBase::subscribersChanged(uint32_t image_subscribers)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (image_subscribers > 0 && !subscribed_)
  {
    // The queue holds every world state the world may publish within the lockstep lag (at the
    // 200 Hz physics rate): none may be dropped, or a frame would land on a later state.
    const uint32_t queue = static_cast<uint32_t>(std::ceil(lag_periods_ * period_ / 0.005)) + 50;
    sub_state_ = nh_.subscribe("sim/world_state", queue, &SimCameraBase::onWorldState, this,
                               ros::TransportHints().tcpNoDelay());
    subscribed_ = true;
    next_frame_ = -1;
    last_stamp_ = -1;
    NODELET_DEBUG("%s: rendering (%u subscribers)", getName().c_str(), image_subscribers);
  }
  else if (image_subscribers == 0 && subscribed_)
  {
    sub_state_.shutdown();
    subscribed_ = false;
    if (lockstep_)
      sendAck(ros::Time(std::max(0.0, last_stamp_)), false);
    NODELET_DEBUG("%s: idle (no subscribers)", getName().c_str());
  }
}

void SimCameraBase::sendAck(const ros::Time& stamp, bool active)
{
  auto ack = boost::make_shared<LockstepAck>();
  ack->consumer = getName();
  ack->stamp = stamp;
  // The next frame comes with the first world state at or after the next multiple of the period
  // (up to a physics step later); the rest of the lag lets the world run on while this frame
  // renders.  The images themselves do not depend on the lag.
  ack->max_lag = lag_periods_ * period_;
  ack->active = active;
  pub_ack_.publish(ack);
}

void SimCameraBase::onWorldState(const WorldStateConstPtr& msg)
{
  const double t = msg->header.stamp.toSec();
  bool first = false;
  if (frameDue(t, first))
    renderState(*msg);
  else if (first && lockstep_)
    // Register with the world on the first state, not only after the first frame: until then the
    // world runs free and could overflow the subscriber queue (states lost, frames on later states).
    sendAck(msg->header.stamp, true);
}

bool SimCameraBase::frameDue(double t, bool& first)
{
  // Under the same lock as subscribersChanged(): a (re)subscription resets the frame timing from
  // the connection thread while a callback of the previous subscription may still be running.
  std::lock_guard<std::mutex> lock(mutex_);
  if (!subscribed_)
    return false;
  if (last_stamp_ >= 0)
  {
    const double dt = t - last_stamp_;
    if (dt < -1e-9)
    {
      NODELET_WARN("%s: sim time went back from %.3f to %.3f s: restarting frame timing", getName().c_str(),
                   last_stamp_, t);
      next_frame_ = -1;
      min_interval_ = INFINITY;
    }
    else if (dt > 1.5 * min_interval_ + 1e-6)
      NODELET_WARN_THROTTLE(5.0, "%s: world states between %.3f and %.3f s lost (queue overflow?): frames "
                            "may land on later states", getName().c_str(), last_stamp_, t);
    if (dt > 1e-9)
      min_interval_ = std::min(min_interval_, dt);
  }
  last_stamp_ = t;
  first = next_frame_ < 0;
  if (first)  // first state after (re)subscribing: frames only on multiples of the period
    next_frame_ = std::ceil(t / period_ - 1e-6) * period_;
  if (t + 1e-9 < next_frame_)
    return false;
  next_frame_ = (std::floor(t / period_ + 1e-6) + 1.0) * period_;
  return true;
}

void SimCameraBase::renderState(const WorldState& state)
{
  const WorldState* msg = &state;
  const wall_building::Body* self = nullptr;
  std::vector<render::Body> bodies;
  bodies.reserve(msg->bodies.size());
  for (const auto& b : msg->bodies)
  {
    if (b.type == Body::TYPE_UAV && b.name == uav_name_)
      self = &b;
    render::Body r;
    r.name = b.name;
    r.type = b.type;
    const Eigen::Isometry3d T = poseOf(b.pose);
    r.position = T.translation();
    r.orientation = Eigen::Quaterniond(T.linear());
    r.size = Eigen::Vector3d(b.size.x, b.size.y, b.size.z);
    bodies.push_back(r);
  }
  if (!self)
  {
    NODELET_WARN_THROTTLE(5.0, "%s: UAV %s is not in sim/world_state: no image", getName().c_str(),
                          uav_name_.c_str());
  }
  else
  {
    const render::Scene scene = render::buildScene(bodies, uav_name_, scene_cfg_);
    renderFrame(scene, poseOf(self->pose) * body_T_cam_, msg->header.stamp);
  }
  if (lockstep_)
    sendAck(msg->header.stamp, true);
}

}  // namespace wall_building

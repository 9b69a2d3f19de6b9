/**
 * @file sim_camera_base.h
 * @brief What the two simulated camera nodelets share: the UAV's true pose from /sim/world_state
 *        plus the sensor mount, the scene, frame timing on sim-time stamps, lazy subscription and
 *        the lockstep acknowledgement.  The rendering itself is in the ROS-free core.
 *
 * Parameters (private; cameras.yaml and uav_frames.yaml loaded by launch/sim_cameras.launch):
 *   ~uav_name (string, required)      UAV whose cameras these are, e.g. uav1
 *   ~seed (int, default 0)            seed of the trial; combined with UAV and camera names
 *   ~lockstep (bool, default true)    acknowledge every frame on sim/lockstep/ack
 *   ~lockstep_lag (default 3) [frame periods]  max_lag of the acks: how far the world may run
 *                                     ahead of the last frame (it renders meanwhile)
 *   ~<section>/rate [Hz]              frame rate (section: depth or fisheye)
 *   ~<section>/mount (string)         key of the optical frame in ~uav_frames/frames
 *   ~uav_frames/frames/<mount>/{xyz [m], rpy [rad]}, ~uav_frames/landing_gear/feet [m]
 *   ~scene/colours/<name> [B, G, R], ~scene/uav_model/...   appearance and UAV model
 * Subscribes sim/world_state (wall_building/WorldState) only while the image has subscribers;
 * publishes sim/lockstep/ack (wall_building/LockstepAck) on the first world state after
 * subscribing (registration) and after each frame.
 */
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <wall_building/WorldState.h>

#include "wall_building/render/scene.h"

namespace wall_building
{
class SimCameraBase : public nodelet::Nodelet
{
public:
  /// @param section name of this camera's parameter section (depth, fisheye)
  explicit SimCameraBase(const std::string& section) : section_(section)
  {
  }

protected:
  /// Camera-specific set-up: parameters (throw std::runtime_error on a bad one) and publishers.
  virtual void initCamera(ros::NodeHandle& nh, ros::NodeHandle& pnh) = 0;
  /// Renders and publishes one frame of `scene` seen from `world_T_cam` at sim time `stamp`.
  virtual void renderFrame(const render::Scene& scene, const Eigen::Isometry3d& world_T_cam,
                           const ros::Time& stamp) = 0;
  /// Advertises the image (image_transport) and camera info topics; the camera renders while the
  /// image has subscribers.  Call once from initCamera.
  void advertise(ros::NodeHandle& nh, const std::string& image_topic, const std::string& info_topic);
  /// A new image message of `info`'s size stamped `stamp` in this camera's frame, and `view`, a
  /// cv::Mat of type `cv_type` over its data to render into.
  sensor_msgs::ImagePtr newImage(const sensor_msgs::CameraInfo& info, const ros::Time& stamp,
                                 const std::string& encoding, int cv_type, size_t bytes_per_pixel,
                                 cv::Mat& view) const;
  /// Publishes a frame with a copy of `info` stamped like it (the image is never touched
  /// afterwards: nodelets in the manager get it without a copy).
  void publish(const sensor_msgs::ImagePtr& image, const sensor_msgs::CameraInfo& info);

  std::string uav_name_, frame_id_;
  uint64_t seed_ = 0;  ///< this camera's seed (logged)
  render::SceneConfig scene_cfg_;

private:
  void onInit() final;
  void loadCommon(ros::NodeHandle& pnh);
  void onWorldState(const WorldStateConstPtr& msg);
  /// Frame timing: true when the world state at sim time `t` [s] is the one to render; `first`:
  /// it is the first state since (re)subscribing.
  bool frameDue(double t, bool& first);
  void renderState(const WorldState& state);
  void sendAck(const ros::Time& stamp, bool active);
  void onSubscribers();
  void subscribersChanged(uint32_t image_subscribers);

  std::string section_;
  double period_ = 0;                ///< [s] sim time between frames
  bool lockstep_ = true;
  Eigen::Isometry3d body_T_cam_ = Eigen::Isometry3d::Identity();
  ros::NodeHandle nh_;
  ros::Subscriber sub_state_;
  ros::Publisher pub_ack_, pub_info_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Publisher pub_image_;
  std::recursive_mutex pub_mutex_;   ///< guards pub_image_ (connect callbacks run on other threads)
  std::mutex mutex_;                 ///< guards sub_state_ and the subscribed flag
  bool subscribed_ = false;
  double next_frame_ = -1;           ///< [s] sim time of the next frame (< 0: not yet known)
  double lag_periods_ = 3.0;         ///< lockstep lag [frame periods]
  double last_stamp_ = -1;           ///< [s] stamp of the last world state
  double min_interval_ = INFINITY;   ///< [s] smallest interval between world states seen
};

/// Stable 64-bit FNV-1a hash (seeds must not depend on the standard library).
uint64_t fnv1a(const std::string& s);

}  // namespace wall_building

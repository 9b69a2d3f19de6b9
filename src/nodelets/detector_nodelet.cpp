/**
 * @file detector_nodelet.cpp
 * @brief The detectors of one UAV (paper Sec. 5.2, 5.3, 6.1, 6.2, 7.1) over the ROS-free core
 *        (include/wall_building/vision): one nodelet with modes switched by a service.
 *
 * Subscribes (only while an output has subscribers): rgbd/depth/image_rect_raw (16UC1 [mm] or
 *   32FC1 [m]) + rgbd/depth/camera_info, bluefox/image_raw (bgr8); optionally
 *   estimation_manager/odom_main (nav_msgs/Odometry) as the world -> body transform (~odom_to_tf).
 * Publishes: detections (wall_building/DetectionArray, world frame: walls in SCAN, bricks in SCAN
 *   and GRASP), estimation_manager/brick/measurement (geometry_msgs/PoseStamped: the UAV pose in the
 *   tracked brick's frame, eq. 6-7, GRASP), ~place (wall_building/DetectionArray with one
 *   Detection of the carried type at the spot; weight 0 and the leftmost visible wall point when the
 *   channel's left end is not in view: move left), ~debug/depth, ~debug/colour (mono8, lazy),
 *   /diagnostics (rate, latency, rejected inputs per reason).
 * Services: ~set_mode (wall_building/SetDetectorMode).  dynamic_reconfigure: cfg/Detection.cfg.
 * Parameters (private): config/detection.yaml, ~body_frame (e.g. uav1/fcu, required), ~initial_mode
 *   (scan | off), ~odom_to_tf (bool), the OCam model ~ocam/... (config/bluefox_ocam.yaml).
 */
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include <wall_building/DetectionArray.h>
#include <wall_building/DetectionConfig.h>
#include <wall_building/SetDetectorMode.h>

#include "detector_core.h"
#include "detector_params.h"

namespace wall_building
{
static_assert(int(Detection::BRICK_RED) == int(vision::TYPE_RED) && int(Detection::BRICK_ORANGE) == int(vision::TYPE_ORANGE) &&
                  int(Detection::WALL) == int(vision::TYPE_WALL) && int(Detection::FUSED) == int(vision::SOURCE_FUSED) &&
                  SetDetectorModeRequest::PLACE == uint8_t(vision::Mode::PLACE),
              "vision types differ from msg/Detection.msg or srv/SetDetectorMode.srv");

class DetectorNodelet : public nodelet::Nodelet
{
  void onInit() override
  {
    nh_ = getNodeHandle();
    ros::NodeHandle pnh = getPrivateNodeHandle();
    try
    {
      params_ = detector_params::load(pnh);
      world_ = params::get<std::string>(pnh, "world_frame", std::string("world"));
      body_frame_ = params::get<std::string>(pnh, "body_frame");
      core_ = std::make_unique<DetectorCore>(render::OcamModel(detector_params::ocam(pnh)), params_);
      const std::string mode = params::get<std::string>(pnh, "initial_mode", std::string("scan"));
      vision::ModeRequest m;
      m.mode = mode == "scan" ? vision::Mode::SCAN : vision::Mode::OFF;
      core_->setMode(m);
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s: cannot start: %s", getName().c_str(), e.what());
      throw;
    }
    tf_ = std::make_unique<tf2_ros::Buffer>(ros::Duration(10.0));
    listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_, nh_);
    if (params::get<bool>(pnh, "odom_to_tf", false))
      sub_odom_ = nh_.subscribe("estimation_manager/odom_main", 50, &DetectorNodelet::onOdom, this);
    auto conn = [this](const ros::SingleSubscriberPublisher&) { connect(); };
    pub_det_ = nh_.advertise<DetectionArray>("detections", 10, conn, conn);
    pub_brick_ = nh_.advertise<geometry_msgs::PoseStamped>("estimation_manager/brick/measurement", 10, conn, conn);
    pub_place_ = pnh.advertise<DetectionArray>("place", 10, conn, conn);
    pub_dbg_depth_ = pnh.advertise<sensor_msgs::Image>("debug/depth", 1, conn, conn);
    pub_dbg_colour_ = pnh.advertise<sensor_msgs::Image>("debug/colour", 1, conn, conn);
    pub_diag_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
    srv_mode_ = pnh.advertiseService("set_mode", &DetectorNodelet::onSetMode, this);
    reconf_ = std::make_unique<dynamic_reconfigure::Server<DetectionConfig>>(reconf_mutex_, pnh);
    DetectionConfig cfg;
    detector_params::toConfig(params_, cfg);
    reconf_->updateConfig(cfg);
    reconf_->setCallback([this](DetectionConfig& c, uint32_t) { onReconfigure(c); });
    diag_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics(); });
    connect();
    NODELET_INFO("%s: detectors ready, world frame %s", getName().c_str(), world_.c_str());
  }

  void connect()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool want = pub_det_.getNumSubscribers() + pub_brick_.getNumSubscribers() + pub_place_.getNumSubscribers() +
                          pub_dbg_depth_.getNumSubscribers() + pub_dbg_colour_.getNumSubscribers() > 0;
    if (want && !subscribed_)
    {
      sub_info_ = nh_.subscribe("rgbd/depth/camera_info", 5, &DetectorNodelet::onInfo, this);
      sub_depth_ = nh_.subscribe("rgbd/depth/image_rect_raw", 2, &DetectorNodelet::onDepth, this);
      sub_colour_ = nh_.subscribe("bluefox/image_raw", 2, &DetectorNodelet::onColour, this);
    }
    else if (!want && subscribed_)
    {
      sub_info_.shutdown();
      sub_depth_.shutdown();
      sub_colour_.shutdown();
    }
    subscribed_ = want;
  }

  /// world_T_frame at `stamp`, false (throttled warning) when unavailable.  An image can arrive a
  /// moment before the transform of its own stamp (separate connections): wait for it up to
  /// kTfWaitMs of wall time (not sim time, which may be held by the lockstep).
  bool lookup(const std::string& frame, const ros::Time& stamp, Eigen::Isometry3d& T)
  {
    static constexpr int kTfWaitMs = 20;
    for (int i = 0; i < kTfWaitMs && !tf_->canTransform(world_, frame, stamp); ++i)
      ros::WallDuration(0.001).sleep();
    try
    {
      T = tf2::transformToEigen(tf_->lookupTransform(world_, frame, stamp));
      return true;
    }
    catch (const tf2::TransformException& e)
    {
      NODELET_WARN_THROTTLE(5.0, "%s: no transform %s -> %s at %.3f: %s", getName().c_str(), world_.c_str(),
                            frame.c_str(), stamp.toSec(), e.what());
      return false;
    }
  }

  void onOdom(const nav_msgs::OdometryConstPtr& m)
  {
    geometry_msgs::TransformStamped t;
    t.header = m->header;
    t.child_frame_id = m->child_frame_id;
    t.transform.translation.x = m->pose.pose.position.x;
    t.transform.translation.y = m->pose.pose.position.y;
    t.transform.translation.z = m->pose.pose.position.z;
    t.transform.rotation = m->pose.pose.orientation;
    tf_->setTransform(t, "odom_to_tf", false);
  }

  void onInfo(const sensor_msgs::CameraInfoConstPtr& m)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    info_ = m;
  }

  void reject(DetectorCore::Reject r, const char* cam)
  {
    if (r != DetectorCore::OK)
      NODELET_WARN_THROTTLE(5.0, "%s: %s image rejected: %s", getName().c_str(), cam, DetectorCore::name(r));
  }

  void onDepth(const sensor_msgs::ImageConstPtr& img)
  {
    const ros::WallTime t0 = ros::WallTime::now();
    Eigen::Isometry3d T;
    const bool have_T = lookup(img->header.frame_id, img->header.stamp, T);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!info_)
    {
      NODELET_WARN_THROTTLE(5.0, "%s: no depth camera_info yet", getName().c_str());
      return;
    }
    vision::DepthResult r;
    cv::Mat dbg;
    const bool want_dbg = pub_dbg_depth_.getNumSubscribers() > 0;
    const auto res = core_->depth(*img, *info_, have_T ? &T : nullptr, have_T ? T.translation().z() - params_.ground_z : NAN,
                                  r, want_dbg ? &dbg : nullptr);
    reject(res, "depth");
    if (res == DetectorCore::OK)
    {
      if (!r.walls.empty() || !r.bricks.empty())
        publishDetections(img->header.stamp, r.walls);
      if (core_->mode().mode == vision::Mode::PLACE && r.place.wall)
        publishPlace(img->header.stamp, r.place);
      if (want_dbg && !dbg.empty())
        pub_dbg_depth_.publish(cv_bridge::CvImage(img->header, "mono8", dbg).toImageMsg());
    }
    stats_[0].add(res == DetectorCore::OK, (ros::WallTime::now() - t0).toSec());
  }

  void onColour(const sensor_msgs::ImageConstPtr& img)
  {
    const ros::WallTime t0 = ros::WallTime::now();
    Eigen::Isometry3d T, body;
    const bool have_T = lookup(img->header.frame_id, img->header.stamp, T);
    std::lock_guard<std::mutex> lock(mutex_);
    vision::ColourResult r;
    cv::Mat dbg;
    const bool want_dbg = pub_dbg_colour_.getNumSubscribers() > 0;
    const auto res = core_->colour(*img, have_T ? &T : nullptr, r, want_dbg ? &dbg : nullptr);
    reject(res, "colour");
    if (res == DetectorCore::OK)
    {
      publishDetections(img->header.stamp, r.bricks);
      if (r.tracked >= 0 && pub_brick_.getNumSubscribers() > 0 && lookup(body_frame_, img->header.stamp, body))
        publishRelative(img->header.stamp, body, r.bricks[r.tracked], r.tracked_heading);
      if (want_dbg && !dbg.empty())
        pub_dbg_colour_.publish(cv_bridge::CvImage(img->header, "mono8", dbg).toImageMsg());
    }
    stats_[1].add(res == DetectorCore::OK, (ros::WallTime::now() - t0).toSec());
  }

  void publishDetections(const ros::Time& stamp, const std::vector<vision::Detection>& dets)
  {
    auto msg = boost::make_shared<DetectionArray>();
    msg->header.stamp = stamp;
    msg->header.frame_id = world_;
    for (const auto& d : dets)
      msg->detections.push_back(detector_params::toMsg(d, msg->header));
    pub_det_.publish(msg);
  }

  void publishPlace(const ros::Time& stamp, const vision::PlaceResult& p)
  {
    auto msg = boost::make_shared<DetectionArray>();
    msg->header.stamp = stamp;
    msg->header.frame_id = world_;
    vision::Detection d;
    d.type = core_->mode().carried;
    d.position = p.complete ? p.position : p.left_end;
    d.heading = p.heading;
    d.length = vision::brickLength(d.type);
    // 1: complete; 0.25: a free stretch whose left border is not in view (move left); 0: no free
    // stretch in view, the position is the wall's leftmost visible point (the mission's PlaceSpot.free)
    d.weight = p.complete ? 1.0 : p.spot ? 0.25 : 0.0;
    d.source = vision::SOURCE_DEPTH;
    msg->detections.push_back(detector_params::toMsg(d, msg->header));
    pub_place_.publish(msg);
  }

  void publishRelative(const ros::Time& stamp, const Eigen::Isometry3d& body, const vision::Detection& b, double eta)
  {
    const Eigen::Vector3d r = vision::BrickRelativePose::relative(body.translation(), b.position, eta);
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    P.linear() = Eigen::AngleAxisd(-eta, Eigen::Vector3d::UnitZ()).toRotationMatrix() * body.linear();
    P.translation() = r;
    auto msg = boost::make_shared<geometry_msgs::PoseStamped>();
    msg->header.stamp = stamp;
    msg->header.frame_id = body_frame_ + "_brick";
    msg->pose = tf2::toMsg(P);
    pub_brick_.publish(msg);
  }

  bool onSetMode(SetDetectorMode::Request& req, SetDetectorMode::Response& res)
  {
    vision::ModeRequest m;
    res.success = detector_params::modeFromRequest(req, m, res.message);
    if (res.success)
    {
      std::lock_guard<std::mutex> lock(mutex_);
      core_->setMode(m);
    }
    return true;
  }

  void onReconfigure(const DetectionConfig& c)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    detector_params::fromConfig(c, params_);
    core_->setParams(params_);
  }

  void diagnostics()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pub_diag_.publish(detector_params::diagnostics(getName(), core_->counts(), stats_, core_->mode()));
  }

  ros::NodeHandle nh_;
  std::unique_ptr<DetectorCore> core_;
  vision::PipelineParams params_;
  std::string world_, body_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  ros::Subscriber sub_info_, sub_depth_, sub_colour_, sub_odom_;
  ros::Publisher pub_det_, pub_brick_, pub_place_, pub_dbg_depth_, pub_dbg_colour_, pub_diag_;
  ros::ServiceServer srv_mode_;
  boost::recursive_mutex reconf_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<DetectionConfig>> reconf_;
  ros::WallTimer diag_timer_;
  sensor_msgs::CameraInfoConstPtr info_;
  std::mutex mutex_;
  bool subscribed_ = false;
  detector_params::Stats stats_[2];
};

}  // namespace wall_building

PLUGINLIB_EXPORT_CLASS(wall_building::DetectorNodelet, nodelet::Nodelet)

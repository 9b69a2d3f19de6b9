/**
 * @file image_sink.cpp
 * @brief Nodelet wall_building/ImageSink: subscribes to images in its manager (no copies) and
 *        counts them; a stand-in consumer for benchmarks and tests of the simulated cameras.
 *
 * Parameters: ~topics (list of image topics, relative to the namespace, required).
 * Sets ~frames/<n> (int, frames received on topic n, 0-based) and ~stamps/<n> (double, header
 * stamp [s] of the last of them) every ~1 s of wall time.
 */
#include <mutex>
#include <utility>
#include <vector>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "ros_params.h"

namespace wall_building
{
class ImageSink : public nodelet::Nodelet
{
  void onInit() override
  {
    ros::NodeHandle nh = getNodeHandle(), pnh = getPrivateNodeHandle();
    std::vector<std::string> topics;
    try
    {
      topics = params::get<std::vector<std::string>>(pnh, "topics");
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s: %s", getName().c_str(), e.what());
      throw;
    }
    counts_.assign(topics.size(), { 0, 0.0 });
    for (size_t i = 0; i < topics.size(); ++i)
      subs_.push_back(nh.subscribe<sensor_msgs::Image>(topics[i], 5, [this, i](const sensor_msgs::ImageConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counts_[i].first;
        counts_[i].second = m->header.stamp.toSec();
      }));
    timer_ = pnh.createWallTimer(ros::WallDuration(1.0), [this, pnh](const ros::WallTimerEvent&) {
      std::vector<std::pair<long, double>> c;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        c = counts_;
      }
      for (size_t i = 0; i < c.size(); ++i)
      {
        pnh.setParam("frames/" + std::to_string(i), static_cast<int>(c[i].first));
        pnh.setParam("stamps/" + std::to_string(i), c[i].second);
      }
    });
  }

  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::vector<std::pair<long, double>> counts_;  ///< per topic: frames, stamp of the last [s]
  ros::WallTimer timer_;
};

}  // namespace wall_building

PLUGINLIB_EXPORT_CLASS(wall_building::ImageSink, nodelet::Nodelet)

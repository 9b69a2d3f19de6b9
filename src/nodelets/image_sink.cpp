/**
 * @file image_sink.cpp
 * @brief Nodelet wall_building/ImageSink: subscribes to images in its manager (no copies) and
 *        counts them; a stand-in consumer for benchmarks and tests of the simulated cameras.
 *
 * Parameters: ~topics (list of image topics, relative to the namespace, required).
 * Sets ~frames/<n> (int, frames received on topic n, 0-based) every ~1 s of wall time.
 */
#include <atomic>
#include <memory>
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
    counts_ = std::make_unique<std::atomic<long>[]>(topics.size());
    for (size_t i = 0; i < topics.size(); ++i)
    {
      counts_[i] = 0;
      subs_.push_back(nh.subscribe<sensor_msgs::Image>(topics[i], 5, [this, i](const sensor_msgs::ImageConstPtr&) {
        ++counts_[i];
      }));
    }
    timer_ = pnh.createWallTimer(ros::WallDuration(1.0), [this, pnh](const ros::WallTimerEvent&) {
      for (size_t i = 0; i < subs_.size(); ++i)
        pnh.setParam("frames/" + std::to_string(i), static_cast<int>(counts_[i]));
    });
  }

  std::vector<ros::Subscriber> subs_;
  std::unique_ptr<std::atomic<long>[]> counts_;
  ros::WallTimer timer_;
};

}  // namespace wall_building

PLUGINLIB_EXPORT_CLASS(wall_building::ImageSink, nodelet::Nodelet)

/**
 * @file sim_depth_camera.cpp
 * @brief Nodelet wall_building/SimDepthCamera: the simulated RealSense D435 depth stream.
 *
 * Publishes (relative to the UAV namespace, as realsense2_camera does):
 *   rgbd/depth/image_rect_raw (sensor_msgs/Image, 16UC1, depth [mm], 0 = invalid)
 *   rgbd/depth/camera_info (sensor_msgs/CameraInfo, plumb_bob, D = 0)
 * Parameters (private, section depth/ of config/cameras.yaml; see also sim_camera_base.h):
 *   width, height [px]; fx, fy, cx, cy [px]; rate [Hz]; mount; wing_visible_prob [-];
 *   noise/{enabled, subpixel [px], baseline [m], correlation_px [px], dropout_fraction [-],
 *          dropout_blob_px [px], left_band, occlusion_shadows, min_range [m], max_range [m]}
 */
#include <memory>

#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "ros_params.h"
#include "sim_camera_base.h"
#include "wall_building/render/depth_camera.h"

namespace wall_building
{
class SimDepthCamera : public SimCameraBase
{
public:
  SimDepthCamera() : SimCameraBase("depth")
  {
  }

private:
  void initCamera(ros::NodeHandle& nh, ros::NodeHandle& pnh) override
  {
    const ros::NodeHandle p(pnh, "depth"), n(pnh, "depth/noise");
    render::PinholeIntrinsics k;
    k.width = params::get<int>(p, "width");
    k.height = params::get<int>(p, "height");
    k.fx = params::range(p, "fx", 1.0, 1e5);
    k.fy = params::range(p, "fy", 1.0, 1e5);
    k.cx = params::range(p, "cx", -1e4, 1e4);
    k.cy = params::range(p, "cy", -1e4, 1e4);
    render::DepthNoiseParams np;
    np.noise = params::get<bool>(n, "enabled");
    np.subpixel = params::get<double>(n, "subpixel");
    np.baseline = params::get<double>(n, "baseline");
    np.correlation_px = params::get<int>(n, "correlation_px");
    np.dropout_fraction = params::get<double>(n, "dropout_fraction");
    np.dropout_blob_px = params::get<int>(n, "dropout_blob_px");
    np.left_band = params::get<bool>(n, "left_band");
    np.occlusion_shadows = params::get<bool>(n, "occlusion_shadows");
    np.min_range = params::get<double>(n, "min_range");
    np.max_range = params::get<double>(n, "max_range");
    const double wing = params::range(p, "wing_visible_prob", 0.0, 1.0);
    camera_ = std::make_unique<render::DepthCameraSim>(k, np, wing, seed_);  // validates, throws

    info_ = boost::make_shared<sensor_msgs::CameraInfo>();
    info_->header.frame_id = frame_id_;
    info_->width = k.width;
    info_->height = k.height;
    info_->distortion_model = "plumb_bob";
    info_->D.assign(5, 0.0);
    info_->K = { k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1 };
    info_->R = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    info_->P = { k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0 };

    advertise(nh, "rgbd/depth/image_rect_raw", "rgbd/depth/camera_info");
  }

  void renderFrame(const render::Scene& scene, const Eigen::Isometry3d& world_T_cam, const ros::Time& stamp) override
  {
    cv::Mat out;
    auto img = newImage(*info_, stamp, "16UC1", CV_16UC1, 2, out);
    camera_->render(scene, world_T_cam, out);
    publish(img, *info_);
  }

  std::unique_ptr<render::DepthCameraSim> camera_;
  sensor_msgs::CameraInfoPtr info_;
};

}  // namespace wall_building

PLUGINLIB_EXPORT_CLASS(wall_building::SimDepthCamera, nodelet::Nodelet)

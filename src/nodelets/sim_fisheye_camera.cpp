/**
 * @file sim_fisheye_camera.cpp
 * @brief Nodelet wall_building/SimFisheyeCamera: the simulated mvBlueFOX-200w + Sunex DSL215.
 *
 * Publishes (relative to the UAV namespace, as the bluefox driver does):
 *   bluefox/image_raw (sensor_msgs/Image, bgr8)
 *   bluefox/camera_info (sensor_msgs/CameraInfo): distortion_model "ocamcalib",
 *     D = [xc, yc, c, d, e, n_pol, pol..., n_invpol, invpol...] (render::OcamModel::toVector),
 *     K = the pinhole that matches the model at the image centre (f = -pol[0]).
 * Reads the OCam calibration from <ocam_ns>/{pol, invpol, xc, yc, c, d, e, width, height, fov_deg}
 * (~ocam_ns, default bluefox/ocam, relative to the UAV namespace: the launch file loads
 * config/bluefox_ocam.yaml there, where the brick detector reads the same model).
 * Parameters (private, section fisheye/ of config/cameras.yaml; see also sim_camera_base.h):
 *   rate [Hz]; mount; noise_sigma [grey levels]; brightness_variation [-] (per-trial gain drawn
 *   uniformly in 1 +- this from the seed); ambient [-]; sun_dir [world]; wing_alpha [-];
 *   ~scene/colours/{sky, sand} [B, G, R]; ~scene/ground/{fine_contrast, coarse_contrast} [-].
 */
#include <memory>
#include <random>

#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "ros_params.h"
#include "sim_camera_base.h"
#include "wall_building/render/fisheye_renderer.h"

namespace wall_building
{
class SimFisheyeCamera : public SimCameraBase
{
public:
  SimFisheyeCamera() : SimCameraBase("fisheye")
  {
  }

private:
  void initCamera(ros::NodeHandle& nh, ros::NodeHandle& pnh) override
  {
    const ros::NodeHandle oc(nh, params::get<std::string>(pnh, "ocam_ns", "bluefox/ocam"));
    render::OcamParams op;
    op.pol = params::vector(oc, "pol");
    op.invpol = params::vector(oc, "invpol");
    op.xc = params::get<double>(oc, "xc");
    op.yc = params::get<double>(oc, "yc");
    op.c = params::get<double>(oc, "c");
    op.d = params::get<double>(oc, "d");
    op.e = params::get<double>(oc, "e");
    op.width = params::get<int>(oc, "width");
    op.height = params::get<int>(oc, "height");
    op.fov_deg = params::range(oc, "fov_deg", 1.0, 359.0);
    const render::OcamModel model(op);  // validates, throws
    const double err = model.roundTripError(2);
    if (err > 0.1)
      throw std::runtime_error("OCam invpol does not invert pol: round trip error " + std::to_string(err) +
                               " px > 0.1 px (refit invpol: scripts/ocam_invpol.py)");

    const ros::NodeHandle p(pnh, "fisheye"), colours(pnh, "scene/colours"), ground(pnh, "scene/ground");
    render::FisheyeParams fp;
    fp.sky = params::colour(colours, "sky");
    fp.ground.sand = params::colour(colours, "sand");
    fp.ground.fine_contrast = params::get<double>(ground, "fine_contrast");
    fp.ground.coarse_contrast = params::get<double>(ground, "coarse_contrast");
    fp.noise_sigma = params::get<double>(p, "noise_sigma");
    fp.ambient = params::get<double>(p, "ambient");
    fp.sun_dir = params::vec3(p, "sun_dir");
    fp.wing_alpha = params::get<double>(p, "wing_alpha");
    const double variation = params::range(p, "brightness_variation", 0.0, 0.9);
    std::mt19937_64 trial(seed_ ^ 0xb1e55edULL);
    fp.brightness = std::uniform_real_distribution<double>(1.0 - variation, 1.0 + variation)(trial);
    renderer_ = std::make_unique<render::FisheyeRenderer>(model, fp, seed_);  // validates, throws
    NODELET_INFO("%s: OCam %dx%d, fov %.0f deg, round trip %.4f px, brightness gain %.3f", getName().c_str(),
                 op.width, op.height, op.fov_deg, err, fp.brightness);

    info_ = boost::make_shared<sensor_msgs::CameraInfo>();
    info_->header.frame_id = frame_id_;
    info_->width = op.width;
    info_->height = op.height;
    info_->distortion_model = render::OcamModel::distortionModelName();
    info_->D = model.toVector();
    const double f = -op.pol[0];
    info_->K = { f, 0, op.yc, 0, f, op.xc, 0, 0, 1 };
    info_->R = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    info_->P = { f, 0, op.yc, 0, 0, f, op.xc, 0, 0, 0, 1, 0 };

    advertise(nh, "bluefox/image_raw", "bluefox/camera_info");
  }

  void renderFrame(const render::Scene& scene, const Eigen::Isometry3d& world_T_cam, const ros::Time& stamp) override
  {
    cv::Mat out;
    auto img = newImage(*info_, stamp, "bgr8", CV_8UC3, 3, out);
    renderer_->render(scene, world_T_cam, out);
    publish(img, *info_);
  }

  std::unique_ptr<render::FisheyeRenderer> renderer_;
  sensor_msgs::CameraInfoPtr info_;
};

}  // namespace wall_building

PLUGINLIB_EXPORT_CLASS(wall_building::SimFisheyeCamera, nodelet::Nodelet)

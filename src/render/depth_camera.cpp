#include "wall_building/render/depth_camera.h"

#include <stdexcept>

namespace wall_building
{
namespace render
{
DepthCameraSim::DepthCameraSim(const PinholeIntrinsics& k, const DepthNoiseParams& noise, double wing_visible_prob,
                               uint64_t seed)
  : renderer_(k, 0.01, noise.max_range + 1.0), noise_(k.width, k.height, k.fx, noise, seed), wing_prob_(wing_visible_prob)
{
  if (!(wing_visible_prob >= 0 && wing_visible_prob <= 1))
    throw std::invalid_argument("depth camera: wing_visible_prob must be in [0, 1]");
}

void DepthCameraSim::render(const Scene& scene, const Eigen::Isometry3d& world_T_cam, cv::Mat& out_mm)
{
  skip_.assign(scene.boxes.size(), 0);
  std::bernoulli_distribution seen(wing_prob_);
  for (size_t i = 0; i < scene.boxes.size(); ++i)
    if (scene.boxes[i].material == Material::TRANSPARENT)
      skip_[i] = !seen(noise_.rng());
  renderer_.render(scene, world_T_cam, inv_depth_, &skip_);
  noise_.apply(inv_depth_, out_mm);
}

}  // namespace render
}  // namespace wall_building

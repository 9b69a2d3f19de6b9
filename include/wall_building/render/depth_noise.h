/**
 * @file depth_noise.h
 * @brief Stereo depth artefacts of an Intel RealSense D435 applied to an ideal inverse-depth image
 *        (ROS-free): z^2 error, left invalid band, occlusion shadows, dropouts, range limits.
 *
 * Model (Grunnet-Jepsen et al., "Best-Known-Methods for Tuning Intel RealSense D400 Depth
 * Cameras", Intel 2018 = paper ref. [38]; "Depth camera tuning / projectors" white papers):
 *  - RMS depth error = z^2 * subpixel / (f * B) [m]: a disparity error of `subpixel` px.  The
 *    default 0.63 px with f = 424 px, B = 50 mm gives 0.60 m at 4.5 m, the paper's outdoor figure
 *    (Sec. 5.2: "RMS error ... approximately 0.6 m" at 4.5 m).  Applied to first order,
 *    z' = z + z^2 subpixel / (f B) * n with n a unit-variance field, so the RMS is exactly the model.
 *  - n is spatially correlated: a grid of independent N(0, 1) values every `correlation_px`
 *    pixels, interpolated bilinearly and renormalised to unit variance at every pixel; a new grid
 *    each frame.
 *  - A pixel is invalid (0) when its match would fall outside the right imager: u < f B / z (the
 *    "left invalid band", width f B / z px; the depth is registered to the left imager), when the
 *    right imager cannot see it (occlusion shadow left of a nearer edge), when z is outside
 *    [min_range, max_range], and in random dropout blobs.
 */
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

namespace wall_building
{
namespace render
{
struct DepthNoiseParams
{
  bool noise = true;              ///< z^2 error and dropouts (the random part)
  double subpixel = 0.63;         ///< [px] RMS disparity error
  double baseline = 0.050;        ///< [m] D435 stereo baseline
  int correlation_px = 8;         ///< [px] spacing of the correlated noise grid (>= 1)
  double dropout_fraction = 0.01; ///< [-] fraction of blobs dropped per frame, in [0, 1)
  int dropout_blob_px = 4;        ///< [px] side of a dropout blob (>= 1)
  bool left_band = true;          ///< invalidate the left band u < f B / z
  bool occlusion_shadows = true;  ///< invalidate what the right imager cannot see
  double min_range = 0.17;        ///< [m] (paper Sec. 5.2: 0.175 m at 848 x 480)
  double max_range = 10.0;        ///< [m] (paper Sec. 2: "range of up to 10 m")
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Quantile function (inverse CDF) of the standard normal distribution, p in (0, 1).
double normalQuantile(double p);

class DepthNoise
{
public:
  /// @param width, height image size [px]; @param fx focal length [px] of the disparity
  DepthNoise(int width, int height, double fx, const DepthNoiseParams& p, uint64_t seed);

  /// inverse depth [1/m] (CV_32FC1, 0 = none) -> depth [mm] (CV_16UC1, 0 = invalid), written
  /// into `out_mm`, which must already have the image size and type (it may wrap a message).
  void apply(const cv::Mat& inv_depth, cv::Mat& out_mm);

  /// Model RMS error [m] at depth z [m].
  double rms(double z) const
  {
    return z * z * p_.subpixel / (fx_ * p_.baseline);
  }
  const DepthNoiseParams& params() const
  {
    return p_;
  }
  std::mt19937_64& rng()
  {
    return rng_;
  }

  /// Occlusion shadows of one row: zr[u] = 0 where the right-image column rr[u] lies more than
  /// half a pixel right of rr[u'] for some u' > u (`none`: rr of a pixel without a surface).
  static void occlusionShadows(const float* rr, float* zr, int w, float none);

private:
  void fillGrid();
  int w_, h_;
  double fx_;
  DepthNoiseParams p_;
  std::mt19937_64 rng_;
  int gw_, gh_;                   ///< noise grid size
  std::vector<float> grid_, rowbuf_;
  std::vector<int> col_cell_;     ///< grid column of each image column
  std::vector<float> col_t_, col_norm_, row_t_, row_norm_;
  int bw_, bh_;                   ///< dropout blob grid size
  std::vector<uint8_t> drop_;
  std::vector<float> z_row_, r_row_, noise_row_;
  std::vector<float> gauss_table_;  ///< normal quantiles of (i + 0.5) / 65536
};

}  // namespace render
}  // namespace wall_building

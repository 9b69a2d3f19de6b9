// The place detection's automatic mask of the carried brick and legs, and its memory of what earlier
// frames of a request saw (paper Sec. 7.1; place_detector.h).
#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "wall_building/vision/place_detector.h"

namespace wall_building
{
namespace vision
{
void PlaceMask::update(const cv::Mat& reduced, double range, int frames)
{
  if (frames_ >= frames || reduced.empty())
    return;
  if (near_.size() != reduced.size())
    near_ = cv::Mat(reduced.size(), CV_32FC1, cv::Scalar(0));
  constexpr float kFar = 1e9f;
  cv::Mat d(reduced.size(), CV_32FC1, cv::Scalar(kFar));
  reduced.copyTo(d, (reduced > 0) & (reduced < range));
  cv::erode(d, d, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));  // 3 x 3 minimum
  for (int y = 0; y < d.rows; ++y)
  {
    const float* a = d.ptr<float>(y);
    float* n = near_.ptr<float>(y);
    for (int x = 0; x < d.cols; ++x)
      if (a[x] < kFar)
        n[x] = n[x] > 0 ? std::min(n[x], a[x]) : a[x];
  }
  ++frames_;
}

void PlaceMask::apply(cv::Mat& reduced, double tolerance) const
{
  if (near_.empty() || near_.size() != reduced.size() || reduced.type() != CV_32FC1)
    return;
  for (int y = 0; y < reduced.rows; ++y)
  {
    const float* n = near_.ptr<float>(y);
    float* r = reduced.ptr<float>(y);
    for (int x = 0; x < reduced.cols; ++x)
      if (n[x] > 0 && !(r[x] > n[x] + float(tolerance)))  // invalid (0, NaN) or still the object
        r[x] = 0.0f;
  }
}

void rememberSeen(std::vector<SeenBin>& seen, const std::vector<SeenBin>& observed, double t, double max_age,
                  double bin)
{
  std::vector<SeenBin> kept;
  kept.reserve(seen.size() + observed.size());
  for (const SeenBin& e : seen)
  {
    if (!(e.t >= t - max_age) || e.t > t)
      continue;
    bool replaced = false;
    for (const SeenBin& o : observed)
      replaced = replaced || (o.xy - e.xy).norm() < 0.5 * bin;
    if (!replaced)
      kept.push_back(e);
  }
  kept.insert(kept.end(), observed.begin(), observed.end());
  constexpr size_t kMax = 1000;  // ~50 m of channel at 0.05 m bins: never reached in one request
  if (kept.size() > kMax)
    kept.erase(kept.begin(), kept.begin() + (kept.size() - kMax));
  seen.swap(kept);
}

}  // namespace vision
}  // namespace wall_building

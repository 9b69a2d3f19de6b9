#include "wall_building/vision/brick_colour.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "wall_building/vision/types.h"

namespace wall_building
{
namespace vision
{
void bgrToHsv(const uint8_t* p, int& h, int& s, int& v)
{
  const int b = p[0], g = p[1], r = p[2];
  v = std::max(b, std::max(g, r));
  const int mn = std::min(b, std::min(g, r));
  const int diff = v - mn;
  s = v == 0 ? 0 : int(std::lround(255.0 * diff / v));
  if (diff == 0)
  {
    h = 0;
    return;
  }
  double hh;
  if (v == r)
    hh = 60.0 * (g - b) / diff;
  else if (v == g)
    hh = 120.0 + 60.0 * (b - r) / diff;
  else
    hh = 240.0 + 60.0 * (r - g) / diff;
  if (hh < 0)
    hh += 360.0;
  h = int(std::lround(hh / 2.0));
  if (h >= 180)
    h -= 180;
}

uint8_t classifyPixel(const ColourTable& t, const uint8_t* bgr)
{
  int h, s, v;
  bgrToHsv(bgr, h, s, v);
  if (t.red1.contains(h, s, v) || t.red2.contains(h, s, v))
    return TYPE_RED;
  if (t.green.contains(h, s, v))
    return TYPE_GREEN;
  if (t.blue.contains(h, s, v))
    return TYPE_BLUE;
  if (t.orange.contains(h, s, v))
    return TYPE_ORANGE;
  return TYPE_UNKNOWN;
}

void whiteMask(const cv::Mat& bgr, const HsvRange& w, cv::Mat& mask)
{
  mask.create(bgr.size(), CV_8UC1);
  if (w.h_min > 0 || w.h_max < 180)
  {
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(w.h_min, w.s_min, w.v_min), cv::Scalar(w.h_max, w.s_max, w.v_max), mask);
    return;
  }
  // S = round(255 (V - min) / V): S <= s_max <=> 510 (V - min) < (2 s_max + 1) V (and >= s_min alike).
  const int smax2 = 2 * w.s_max + 1, smin2 = 2 * w.s_min - 1;
  for (int r = 0; r < bgr.rows; ++r)
  {
    const uint8_t* p = bgr.ptr<uint8_t>(r);
    uint8_t* m = mask.ptr<uint8_t>(r);
    for (int c = 0; c < bgr.cols; ++c, p += 3)
    {
      const int v = std::max(p[0], std::max(p[1], p[2]));
      const int mn = std::min(p[0], std::min(p[1], p[2]));
      const int d510 = 510 * (v - mn);
      const bool ok = v >= w.v_min && v <= w.v_max && d510 < smax2 * v && (w.s_min == 0 || d510 > smin2 * v);
      m[c] = ok ? 255 : 0;
    }
  }
}

}  // namespace vision
}  // namespace wall_building

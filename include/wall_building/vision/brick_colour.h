/**
 * @file brick_colour.h
 * @brief HSV segmentation of paper Table 1 (OpenCV 8-bit HSV: H in [0, 180], S, V in [0, 255]).
 *        ORANGE has no Table 1 row: its range is a project choice (config/detection.yaml).
 */
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace wall_building
{
namespace vision
{
struct HsvRange
{
  int h_min = 0, h_max = 180, s_min = 0, s_max = 255, v_min = 0, v_max = 255;
  bool contains(int h, int s, int v) const
  {
    return h >= h_min && h <= h_max && s >= s_min && s <= s_max && v >= v_min && v <= v_max;
  }
};

/// Table 1 (white, red1, red2, green, blue) + orange.
struct ColourTable
{
  HsvRange white{ 0, 180, 0, 60, 180, 255 };
  HsvRange red1{ 0, 8, 70, 255, 80, 255 };
  HsvRange red2{ 160, 180, 70, 255, 80, 255 };
  HsvRange green{ 44, 80, 60, 255, 60, 255 };
  HsvRange blue{ 80, 130, 60, 255, 60, 255 };
  HsvRange orange{ 9, 25, 150, 255, 80, 255 };
};

/// OpenCV's 8-bit BGR -> HSV of one pixel (cv::COLOR_BGR2HSV, same rounding).
void bgrToHsv(const uint8_t* bgr, int& h, int& s, int& v);

/// TYPE_RED / GREEN / BLUE / ORANGE of one BGR pixel, TYPE_UNKNOWN otherwise (white is not a type).
uint8_t classifyPixel(const ColourTable& t, const uint8_t* bgr);

/// inRange(cvtColor(bgr, HSV), white) without the full conversion: 255 where white.  Equal to
/// the OpenCV pipeline when the white range has h 0-180 (checked by a test); otherwise it falls
/// back to the conversion.
void whiteMask(const cv::Mat& bgr, const HsvRange& white, cv::Mat& mask);

}  // namespace vision
}  // namespace wall_building

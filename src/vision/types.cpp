#include "wall_building/vision/types.h"

#include <cmath>

namespace wall_building
{
namespace vision
{
double brickLength(uint8_t type)
{
  switch (type)
  {
    case TYPE_RED:
      return 0.30;
    case TYPE_GREEN:
      return 0.60;
    case TYPE_BLUE:
      return 1.20;
    case TYPE_ORANGE:
      return 1.80;
    default:
      return 0.0;
  }
}

double wrapHalf(double a)
{
  a = std::fmod(a, M_PI);
  if (a < 0)
    a += M_PI;
  return a >= M_PI ? 0.0 : a;
}

double halfAngleDiff(double a, double b)
{
  const double d = wrapHalf(a - b);
  return d > M_PI / 2 ? M_PI - d : d;
}

double wrapPi(double a)
{
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0)
    a += 2 * M_PI;
  return a - M_PI;
}

}  // namespace vision
}  // namespace wall_building

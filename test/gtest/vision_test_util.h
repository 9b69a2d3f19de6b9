/**
 * @file vision_test_util.h
 * @brief Shared by the detector gtests on rendered images: the detector's depth intrinsics of the
 *        renderers' D435 model (render_test_util.h d435()).
 */
#pragma once

#include "render_test_util.h"
#include "wall_building/vision/pipeline.h"

namespace wall_building
{
namespace vision
{
namespace test
{
/// The D435 model of the renderer tests as the detector's DepthIntrinsics.
inline DepthIntrinsics depthK()
{
  const render::PinholeIntrinsics k = render::test::d435();
  DepthIntrinsics v;
  v.width = k.width;
  v.height = k.height;
  v.fx = k.fx;
  v.fy = k.fy;
  v.cx = k.cx;
  v.cy = k.cy;
  return v;
}
}  // namespace test
}  // namespace vision
}  // namespace wall_building

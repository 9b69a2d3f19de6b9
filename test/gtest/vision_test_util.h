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
  return depthIntrinsicsOf(render::test::d435());
}
}  // namespace test
}  // namespace vision
}  // namespace wall_building

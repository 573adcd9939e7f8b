// Host mirrors of shaders/common/preprocess_params.glsl, with the layout checked.
#pragma once

#include "gpu/shader_math.hpp"

namespace semap::shader {
#include "common/preprocess_params.glsl"
}  // namespace semap::shader

SEMAP_STD430_SIZE(semap::shader::DepthMetricParams, 32);
SEMAP_STD430_SIZE(semap::shader::ImageParams, 32);
SEMAP_STD430_OFFSET(semap::shader::ImageParams, width, 16);
SEMAP_STD430_SIZE(semap::shader::PyramidParams, 32);

// Host mirrors of shaders/common/cnn_params.glsl, with the std430 layout checked.
#pragma once

#include "gpu/shader_math.hpp"

namespace semap::shader {
#include "common/cnn_params.glsl"
}  // namespace semap::shader

SEMAP_STD430_SIZE(semap::shader::ConvParams, 32);
SEMAP_STD430_SIZE(semap::shader::ConvBlockParams, 48);
SEMAP_STD430_OFFSET(semap::shader::ConvBlockParams, block, 32);
SEMAP_STD430_SIZE(semap::shader::PoolParams, 32);
SEMAP_STD430_SIZE(semap::shader::EltwiseParams, 16);
SEMAP_STD430_SIZE(semap::shader::PlaneParams, 48);
SEMAP_STD430_OFFSET(semap::shader::PlaneParams, c, 32);

// Host mirrors of shaders/common/fusion_params.glsl, with the layout checked.
#pragma once

#include "gpu/shader_math.hpp"

namespace semap::shader {
#include "common/fusion_params.glsl"
}  // namespace semap::shader

SEMAP_STD430_SIZE(semap::shader::BlockFusionParams, 32);
SEMAP_STD430_SIZE(semap::shader::LabelUpdateParams, 16);
SEMAP_STD430_SIZE(semap::shader::LabelRenderParams, 16);
SEMAP_STD430_SIZE(semap::shader::SurfelCompactParams, 16);
SEMAP_STD430_SIZE(semap::shader::SurfelClassMapParams, 16);
SEMAP_STD430_SIZE(semap::shader::SurfelFusionParams, 128);
SEMAP_STD430_OFFSET(semap::shader::SurfelFusionParams, width, 80);

// Host mirrors of shaders/common/segment_params.glsl, with the layout checked.
#pragma once

#include "gpu/shader_math.hpp"

namespace semap::shader {
#include "common/segment_params.glsl"
}  // namespace semap::shader

SEMAP_STD430_SIZE(semap::shader::GeometricEdgeParams, 32);
SEMAP_STD430_SIZE(semap::shader::SemanticEdgeParams, 32);
SEMAP_STD430_SIZE(semap::shader::ComponentParams, 16);
SEMAP_STD430_SIZE(semap::shader::LabelWriteParams, 112);
SEMAP_STD430_SIZE(semap::shader::LabelHistogramParams, 16);
SEMAP_STD430_OFFSET(semap::shader::LabelWriteParams, width, 80);

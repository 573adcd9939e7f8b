// Host mirrors of shaders/common/slam_params.glsl and common/surfel.glsl, with the layout checked.
#pragma once

#include "gpu/shader_math.hpp"

namespace semap::shader {
#include "common/slam_params.glsl"
#include "common/surfel.glsl"
}  // namespace semap::shader

SEMAP_STD430_SIZE(semap::shader::BilateralParams, 32);
SEMAP_STD430_SIZE(semap::shader::IntensityParams, 32);
SEMAP_STD430_SIZE(semap::shader::IcpParams, 128);
SEMAP_STD430_OFFSET(semap::shader::IcpParams, robust, 64);
SEMAP_STD430_OFFSET(semap::shader::IcpParams, width, 96);
SEMAP_STD430_OFFSET(semap::shader::IcpParams, rgb_weight, 124);
SEMAP_STD430_SIZE(semap::shader::IcpMotion, 32);
SEMAP_STD430_SIZE(semap::shader::SurfelRenderParams, 128);
SEMAP_STD430_OFFSET(semap::shader::SurfelRenderParams, width, 80);
SEMAP_STD430_OFFSET(semap::shader::SurfelRenderParams, max_footprint, 112);
SEMAP_STD430_SIZE(semap::shader::SurfelFuseParams, 128);
SEMAP_STD430_OFFSET(semap::shader::SurfelFuseParams, frame, 96);
SEMAP_STD430_OFFSET(semap::shader::SurfelFuseParams, coarsen_ratio, 124);
SEMAP_STD430_SIZE(semap::shader::SurfelAssociateParams, 128);
SEMAP_STD430_OFFSET(semap::shader::SurfelAssociateParams, width, 80);
SEMAP_STD430_OFFSET(semap::shader::SurfelAssociateParams, mode, 120);
SEMAP_STD430_SIZE(semap::shader::SurfelCleanupParams, 32);
SEMAP_STD430_SIZE(semap::shader::Surfel, 64);
SEMAP_STD430_OFFSET(semap::shader::Surfel, normal_radius, 16);
SEMAP_STD430_OFFSET(semap::shader::Surfel, color_time, 32);
SEMAP_STD430_OFFSET(semap::shader::Surfel, label_created, 48);

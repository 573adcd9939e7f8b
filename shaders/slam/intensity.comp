#version 450
// RGBA8 colour -> intensity in [0, 1] (common/filter.glsl intensity_of), averaged over
// stride × stride blocks so one kernel makes every pyramid level from the full image.
#include "common/filter.glsl"
#include "common/slam_params.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_UINT(0, ColorIn, color_in);  // a texel buffer in slam/intensity_texels
layout(std430, binding = 1) writeonly buffer IntensityOut { float intensity_out[]; };
layout(push_constant) uniform Push { IntensityParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.out_width || xy.y >= p.out_height) return;
  float sum = 0.0f;
  for (uint dy = 0u; dy < p.stride; ++dy)
    for (uint dx = 0u; dx < p.stride; ++dx)
      sum += intensity_of(LOAD1(color_in, (xy.y * p.stride + dy) * p.in_width + xy.x * p.stride + dx));
  intensity_out[xy.y * p.out_width + xy.x] = sum / float(p.stride * p.stride);
}

#version 450
// One 2× pyramid level of metric depth (common/depth.glsl pyramid_depth).
#include "common/depth.glsl"
#include "common/preprocess_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer DepthIn { float depth_in[]; };
layout(std430, binding = 1) writeonly buffer DepthOut { float depth_out[]; };
layout(push_constant) uniform Push { PyramidParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.out_width || xy.y >= p.out_height) return;
  const uint i = 2u * xy.y * p.in_width + 2u * xy.x;  // out sizes are floor(in / 2): i+1, i+W exist
  depth_out[xy.y * p.out_width + xy.x] =
      pyramid_depth(depth_in[i], depth_in[i + 1u], depth_in[i + p.in_width], depth_in[i + p.in_width + 1u], p.max_diff);
}

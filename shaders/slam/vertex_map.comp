#version 450
// Metric depth -> camera-space vertex map, w = 1 where valid (common/camera.glsl).
#include "common/camera.glsl"
#include "common/preprocess_params.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_FLOAT(0, DepthIn, depth_in);  // a texel buffer in slam/vertex_map_texels
layout(std430, binding = 1) writeonly buffer VertexOut { vec4 vertex_out[]; };
layout(push_constant) uniform Push { ImageParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const float d = LOAD1(depth_in, i);
  vertex_out[i] = d > 0.0f ? vec4(back_project(p.intrinsics, float(xy.x), float(xy.y), d), 1.0f) : vec4(0.0f);
}

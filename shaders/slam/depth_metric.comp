#version 450
// Sensor depth -> metric depth in metres, 0 where invalid (common/depth.glsl).
#include "common/depth.glsl"
#include "common/preprocess_params.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_UINT(0, DepthIn, depth_in);  // uint16 pairs or float bits; a texel buffer in slam/depth_metric_texels
layout(std430, binding = 1) writeonly buffer DepthOut { float depth_out[]; };
layout(push_constant) uniform Push { DepthMetricParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  float d;
  if (p.raw_u16 != 0u) {
    const uint raw = (LOAD1(depth_in, i >> 1) >> ((i & 1u) * 16u)) & 0xFFFFu;  // little-endian pairs
    d = depth_from_raw(raw, p.invalid_raw, p.scale, p.min_m, p.max_m);
  } else {
    d = metric_depth(uintBitsToFloat(LOAD1(depth_in, i)), p.min_m, p.max_m);
  }
  depth_out[i] = d;
}

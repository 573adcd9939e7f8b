#version 450
// 8-bit interleaved RGB (OpenCV CV_8UC3 in RGB order, packed into 32-bit words) -> the
// network's normalised planar float input (common/cnn_params.glsl normalize_channel).
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer RgbIn { uint rgb_in[]; };
layout(std430, binding = 1) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { PlaneParams p; };

uint byte_at(uint i) { return (rgb_in[i >> 2u] >> ((i & 3u) * 8u)) & 0xFFu; }

void main() {
  const uvec2 g = gl_GlobalInvocationID.xy;
  if (g.x >= p.w || g.y >= p.h) return;
  const uint i = g.y * p.w + g.x;
  const uint plane = p.h * p.w;
  for (uint c = 0u; c < 3u; ++c)
    act_out[c * plane + i] = normalize_channel(byte_at(3u * i + c), p.mean[c], p.inv_std[c]);
}

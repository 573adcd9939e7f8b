#version 450
// Softmax over the channel axis of a C×H×W tensor, one invocation per pixel (max-subtracted
// for range safety).
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer ActIn { float act_in[]; };
layout(std430, binding = 1) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { PlaneParams p; };

void main() {
  const uvec2 g = gl_GlobalInvocationID.xy;
  if (g.x >= p.w || g.y >= p.h) return;
  const uint plane = p.h * p.w;
  const uint i = g.y * p.w + g.x;
  float m = act_in[i];
  for (uint c = 1u; c < p.c; ++c) m = max(m, act_in[c * plane + i]);
  float sum = 0.0f;
  for (uint c = 0u; c < p.c; ++c) sum += exp(act_in[c * plane + i] - m);
  const float inv = 1.0f / sum;
  for (uint c = 0u; c < p.c; ++c) act_out[c * plane + i] = exp(act_in[c * plane + i] - m) * inv;
}

#version 450
// Class map: the channel with the largest value per pixel (the first one on ties).
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer Scores { float scores[]; };
layout(std430, binding = 1) writeonly buffer Labels { uint labels[]; };
layout(push_constant) uniform Push { PlaneParams p; };

void main() {
  const uvec2 g = gl_GlobalInvocationID.xy;
  if (g.x >= p.w || g.y >= p.h) return;
  const uint plane = p.h * p.w;
  const uint i = g.y * p.w + g.x;
  float best = scores[i];
  uint label = 0u;
  for (uint c = 1u; c < p.c; ++c) {
    const float v = scores[c * plane + i];
    if (v > best) {
      best = v;
      label = c;
    }
  }
  labels[i] = label;
}

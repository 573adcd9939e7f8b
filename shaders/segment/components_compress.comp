#version 450
// Pass 3 of the union-find components: every pixel points straight at its root, the smallest
// pixel index of its component, so a component's label is the same whatever the scheduling.
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) coherent buffer Labels { uint labels[]; };
layout(push_constant) uniform Push { ComponentParams p; };

const uint NO_LABEL = 0xFFFFFFFFu;

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  uint a = labels[i];
  if (a == NO_LABEL) return;
  uint next = labels[a];
  while (next != a) {
    a = next;
    next = labels[a];
  }
  labels[i] = a;
}

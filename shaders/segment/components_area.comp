#version 450
// Segment statistics: pixel count per component root (area[root] += 1). The area buffer is
// zeroed by the host stream before the dispatch.
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer Labels { uint labels[]; };
layout(std430, binding = 1) buffer Area { uint area[]; };
layout(push_constant) uniform Push { ComponentParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint root = labels[xy.y * p.width + xy.x];
  if (root != 0xFFFFFFFFu) atomicAdd(area[root], 1u);
}

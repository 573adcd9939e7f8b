#version 450
// 3×3 median of the CNN's class map S̃^c (W/8 × H/8), borders replicated, to remove isolated
// cells before the semantic edges (paper §III-C).
#include "common/edges.glsl"
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer ClassIn { uint class_in[]; };
layout(std430, binding = 1) writeonly buffer ClassOut { uint class_out[]; };
layout(push_constant) uniform Push { SemanticEdgeParams p; };

uint at(int x, int y) {
  x = clamp(x, 0, int(p.cells_x) - 1);
  y = clamp(y, 0, int(p.cells_y) - 1);
  return class_in[uint(y) * p.cells_x + uint(x)];
}

void main() {
  const ivec2 c = ivec2(gl_GlobalInvocationID.xy);
  if (c.x >= int(p.cells_x) || c.y >= int(p.cells_y)) return;
  class_out[uint(c.y) * p.cells_x + uint(c.x)] =
      median9(at(c.x - 1, c.y - 1), at(c.x, c.y - 1), at(c.x + 1, c.y - 1),
              at(c.x - 1, c.y), at(c.x, c.y), at(c.x + 1, c.y),
              at(c.x - 1, c.y + 1), at(c.x, c.y + 1), at(c.x + 1, c.y + 1));
}

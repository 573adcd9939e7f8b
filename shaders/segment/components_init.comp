#version 450
// Connected components of the non-edge pixels (4-connectivity), union-find on the device in
// three passes after Playne & Hawick 2018: init, merge, compress. Pass 1: every non-edge pixel
// starts as its own root, linked straight to its left or upper neighbour when that one is
// also non-edge (which saves most of the merge work); edge pixels get NO_LABEL.
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer EdgeIn { uint edge_in[]; };
layout(std430, binding = 1) writeonly buffer LabelOut { uint label_out[]; };
layout(push_constant) uniform Push { ComponentParams p; };

const uint NO_LABEL = 0xFFFFFFFFu;

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  uint label = NO_LABEL;
  if (edge_in[i] == 0u) {
    label = i;
    if (xy.x > 0u && edge_in[i - 1u] == 0u) label = i - 1u;
    else if (xy.y > 0u && edge_in[i - p.width] == 0u) label = i - p.width;
  }
  label_out[i] = label;
}

#version 450
// The per-surfel baseline's probabilities follow the map's compaction (slam/surfel_cleanup's
// remap): entry id moves to remap[id], removed surfels' entries are dropped.
#include "common/fusion_params.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Remap { uint remap[]; };
layout(std430, binding = 1) readonly buffer ProbIn { float prob_in[]; };
layout(std430, binding = 2) readonly buffer StampIn { uint stamp_in[]; };
layout(std430, binding = 3) writeonly buffer ProbOut { float prob_out[]; };
layout(std430, binding = 4) writeonly buffer StampOut { uint stamp_out[]; };
layout(push_constant) uniform Push { SurfelCompactParams p; };

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= p.remap_count) return;
  const uint to = remap[id];
  if (to == 0xFFFFFFFFu) return;
  for (uint c = 0u; c < p.classes; ++c) prob_out[to * p.classes + c] = prob_in[id * p.classes + c];
  stamp_out[to] = stamp_in[id];
}

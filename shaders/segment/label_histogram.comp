#version 450
// How many surfels hold each label (holders[l] += 1), for recycling labels no surfel holds.
// The histogram is zeroed by the host stream before the dispatch.
#include "common/label.glsl"
#include "common/segment_params.glsl"
#include "common/surfel.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 1) buffer Holders { uint holders[]; };
layout(push_constant) uniform Push { LabelHistogramParams p; };

void main() {
  const uint s = gl_GlobalInvocationID.x;
  if (s >= p.surfel_count) return;
  const uint l = surfel_label_decode(surfels[s].label_created.x);
  if (l < p.label_capacity) atomicAdd(holders[l], 1u);
}

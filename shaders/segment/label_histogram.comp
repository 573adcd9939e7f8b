#version 450
// How many surfels hold each label (holders[l] += 1), for recycling labels no surfel holds, and
// each surfel's label moved to the label it resolves to (resolve[l]: the root after merges).
// Without the move a merged-away label stays in use as long as one surfel that was not seen
// again holds it, and its slot, probabilities and all, counts in the table though nothing reads
// them any more; with it, recycling frees every merged-away label at its next pass. The
// rendered maps are the same either way (they resolve labels as they draw). The histogram is
// zeroed by the host stream before the dispatch.
#include "common/label.glsl"
#include "common/segment_params.glsl"
#include "common/surfel.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 1) buffer Holders { uint holders[]; };
layout(std430, binding = 2) readonly buffer Resolve { uint resolve[]; };
layout(push_constant) uniform Push { LabelHistogramParams p; };

void main() {
  const uint s = gl_GlobalInvocationID.x;
  if (s >= p.surfel_count) return;
  uint l = surfel_label_decode(surfels[s].label_created.x);
  if (l >= p.label_capacity) return;
  const uint root = resolve[l];
  if (root != l && root < p.label_capacity) {
    surfels[s].label_created.x = surfel_label_encode(root);
    l = root;
  }
  atomicAdd(holders[l], 1u);
}

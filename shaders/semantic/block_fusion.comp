#version 450
// Accumulates one frame of eqs. 5–8: a workgroup per 8×8 block v of the rendered label map L;
// every label l present in the block adds γ = |C_v,l| / |C_v| times the CNN's S̃(v) to its
// weighted sum and γ to its weight (fixed point, integer atomics; common/fusion_params.glsl).
// Pixels without a label (φ = NO_LABEL) are left out of C_v.
#include "common/fusion.glsl"
#include "common/fusion_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;  // the block: cell × cell invocations
layout(std430, binding = 0) readonly buffer LabelMap { uint label_map[]; };  // L, H × W
layout(std430, binding = 1) readonly buffer Prob { float prob[]; };          // S̃, N × cells (NCHW)
layout(std430, binding = 2) buffer WeightedSum { uint weighted_sum[]; };     // label × N, fixed point
layout(std430, binding = 3) buffer GammaSum { uint gamma_sum[]; };           // label, fixed point
layout(push_constant) uniform Push { BlockFusionParams p; };

const uint NO_LABEL = 0xFFFFFFFFu;
shared uint block_labels[gl_WorkGroupSize.x * gl_WorkGroupSize.y];

void main() {
  const uint lane = gl_LocalInvocationIndex;
  const uint lanes = gl_WorkGroupSize.x * gl_WorkGroupSize.y;
  const uvec2 xy = gl_WorkGroupID.xy * gl_WorkGroupSize.xy + gl_LocalInvocationID.xy;
  uint label = NO_LABEL;
  if (xy.x < p.width && xy.y < p.height) label = label_map[xy.y * p.width + xy.x];
  if (label >= p.label_capacity) label = NO_LABEL;  // never index outside the label table
  block_labels[lane] = label;
  barrier();
  if (label == NO_LABEL) return;
  uint labelled = 0u, same = 0u;
  bool first = true;
  for (uint j = 0u; j < lanes; ++j) {
    const uint other = block_labels[j];
    if (other != NO_LABEL) ++labelled;
    if (other == label) {
      ++same;
      if (j < lane) first = false;
    }
  }
  if (!first) return;  // one invocation per distinct label adds the block's contribution
  const float gamma = block_weight(same, labelled);
  const uint cells = p.cells_x * p.cells_y;
  const uint cell = gl_WorkGroupID.y * p.cells_x + gl_WorkGroupID.x;
  for (uint c = 0u; c < p.classes; ++c)
    atomicAdd(weighted_sum[label * p.classes + c], uint(gamma * prob[c * cells + cell] * FUSION_SCALE + 0.5f));
  atomicAdd(gamma_sum[label], uint(gamma * FUSION_SCALE + 0.5f));
}

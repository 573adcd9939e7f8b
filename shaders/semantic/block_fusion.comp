#version 450
// Accumulates one frame of eqs. 5–8: one invocation per 8×8 block v of the rendered label map
// L. It counts the block's labelled pixels |C_v| and, per label l present, |C_v,l|, then adds
// γ = |C_v,l| / |C_v| times the CNN's S̃(v) to l's weighted sum and γ to its weight (fixed point,
// integer atomics; common/fusion_params.glsl). Pixels without a label (φ = NO_LABEL) are left
// out of C_v. A block rarely holds more than a few labels, so a short private list beats a
// workgroup per block with shared memory and barriers (3-4× slower on lavapipe).
#include "common/fusion.glsl"
#include "common/fusion_params.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint CELL = 8;  // block side; the list holds up to CELL² labels

layout(std430, binding = 0) readonly buffer LabelMap { uint label_map[]; };  // L, H × W
layout(std430, binding = 1) readonly buffer Prob { float prob[]; };          // S̃, N × cells (NCHW)
layout(std430, binding = 2) buffer WeightedSum { uint weighted_sum[]; };     // label × N, fixed point
layout(std430, binding = 3) buffer GammaSum { uint gamma_sum[]; };           // label, fixed point
layout(push_constant) uniform Push { BlockFusionParams p; };

const uint NO_LABEL = 0xFFFFFFFFu;

void main() {
  const uint cell = gl_GlobalInvocationID.x;
  const uint cells = p.cells_x * p.cells_y;
  if (cell >= cells) return;
  const uint s = cell % p.cells_x, t = cell / p.cells_x;
  uint labels[CELL * CELL];
  uint counts[CELL * CELL];
  uint distinct = 0u, labelled = 0u;
  for (uint y = CELL * t; y < min(CELL * (t + 1u), p.height); ++y)
    for (uint x = CELL * s; x < min(CELL * (s + 1u), p.width); ++x) {
      const uint l = label_map[y * p.width + x];
      if (l >= p.label_capacity) continue;  // φ, or beyond the table: never indexed
      ++labelled;
      uint k = 0u;
      while (k < distinct && labels[k] != l) ++k;
      if (k == distinct) {
        labels[k] = l;
        counts[k] = 0u;
        ++distinct;
      }
      ++counts[k];
    }
  for (uint k = 0u; k < distinct; ++k) {
    const uint l = labels[k];
    const float gamma = block_weight(counts[k], labelled);
    for (uint c = 0u; c < p.classes; ++c)
      atomicAdd(weighted_sum[l * p.classes + c], uint(gamma * prob[c * cells + cell] * FUSION_SCALE + 0.5f));
    atomicAdd(gamma_sum[l], uint(gamma * FUSION_SCALE + 0.5f));
  }
}

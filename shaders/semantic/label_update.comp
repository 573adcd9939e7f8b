#version 450
// Applies one frame's accumulated block sums to every label's (P(c), Γ) (eq. 8), renormalising
// against fixed-point rounding, and clears the sums for the next frame.
#include "common/fusion.glsl"
#include "common/fusion_params.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) buffer WeightedSum { uint weighted_sum[]; };
layout(std430, binding = 1) buffer GammaSum { uint gamma_sum[]; };
layout(std430, binding = 2) buffer Probabilities { float probabilities[]; };  // label × N
layout(std430, binding = 3) buffer Confidence { float confidence[]; };        // Γ per label
layout(push_constant) uniform Push { LabelUpdateParams p; };

void main() {
  const uint l = gl_GlobalInvocationID.x;
  if (l >= p.label_count) return;
  const uint fixed_gamma = gamma_sum[l];
  if (fixed_gamma == 0u) return;
  const float gamma = float(fixed_gamma) / FUSION_SCALE;
  const float big_gamma = confidence[l];
  float total = 0.0f;
  for (uint c = 0u; c < p.classes; ++c) {
    const uint k = l * p.classes + c;
    const float fused = fuse_probability(big_gamma, probabilities[k], float(weighted_sum[k]) / FUSION_SCALE, gamma);
    probabilities[k] = fused;
    total += fused;
    weighted_sum[k] = 0u;
  }
  if (total > 0.0f)
    for (uint c = 0u; c < p.classes; ++c) probabilities[l * p.classes + c] /= total;
  confidence[l] = big_gamma + gamma;
  gamma_sum[l] = 0u;
}

// Segment-wise probability fusion (paper eqs. 5–8, DESIGN.md "Probability fusion"), shared by
// semantic/block_fusion, semantic/label_update and their CPU references.
#ifndef SEMAP_COMMON_FUSION_GLSL
#define SEMAP_COMMON_FUSION_GLSL
#include "common/shared.glsl"

// Eq. 8 for one class: P ← (Γ P + γ P_t) / (Γ + γ). `weighted` is γ P_t, or, within one frame,
// Σ_v γ_v P_t(v) over all blocks v that see the label, with `gamma` = Σ_v γ_v: the updates of
// one frame are convex combinations and commute, so accumulating them and applying once gives
// the same distribution as applying block by block (both stay normalised: Z = 1 up to rounding).
SEMAP_FN float fuse_probability(float big_gamma, float p, float weighted, float gamma) {
  return (big_gamma * p + weighted) / (big_gamma + gamma);
}

// γ = |C_v,l| / |C_v| (eqs. 5–6): the fraction of a block's labelled pixels carrying label l.
SEMAP_FN float block_weight(uint pixels_with_label, uint labelled_pixels) {
  return labelled_pixels == 0u ? 0.0f : float(pixels_with_label) / float(labelled_pixels);
}

// Merging labels a and b: the Γ-weighted mean of their distributions, Γ = Γ_a + Γ_b.
SEMAP_FN float merge_probability(float gamma_a, float p_a, float gamma_b, float p_b) {
  const float g = gamma_a + gamma_b;
  return g > 0.0f ? (gamma_a * p_a + gamma_b * p_b) / g : 0.5f * (p_a + p_b);
}

// SemanticFusion's recursive Bayesian update of one surfel class (the per-surfel baseline):
// P(c) ← P(c) · P_t(c), renormalised by the caller. A surfel never observed (all zero) starts
// from the uniform prior, so its first update gives P_t itself.
SEMAP_FN float bayes_probability(float p, float observed, float prior_sum) {
  return (prior_sum > 0.0f ? p : 1.0f) * observed;
}

#endif

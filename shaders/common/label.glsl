// A surfel's segment label and its confidence (DESIGN.md "Segments and labels", Tateno et al.
// 2015): agreeing observations raise the confidence, disagreeing ones lower it, and at zero
// the observed label replaces the held one. Shared by the fusion kernel and its CPU reference.
#ifndef SEMAP_COMMON_LABEL_GLSL
#define SEMAP_COMMON_LABEL_GLSL
#include "common/shared.glsl"

#define SEMAP_NO_LABEL 0xFFFFFFFFu

// Returns uvec2(label, confidence) after observing `seen` (SEMAP_NO_LABEL: no observation).
SEMAP_FN uvec2 label_observe(uint label, uint confidence, uint seen, uint max_confidence) {
  if (seen == SEMAP_NO_LABEL) return uvec2(label, confidence);
  if (label == SEMAP_NO_LABEL || confidence == 0u) return uvec2(seen, 1u);
  if (seen == label) return uvec2(label, min(confidence + 1u, max_confidence));
  return uvec2(label, confidence - 1u);
}

#endif

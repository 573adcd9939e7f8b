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

// Pixels searched around an unlabelled surfel's projection when its own pixel has no frame
// label (an edge pixel of B, or a dropped small segment): without it, surfels that are only ever
// seen on edges never take a label, and the class map leaves them blank (~10% of the pixels of
// the held-out rooms).
#define SEMAP_LABEL_FILL_RADIUS 2

// Whether a surfel holding (label, confidence) may borrow a neighbouring pixel's label.
SEMAP_FN bool label_may_borrow(uint label, uint confidence) { return label == SEMAP_NO_LABEL || confidence == 0u; }

// Surfels store label + 1 in label_created.x so that 0 (zeroed memory, a new surfel) means
// "no label"; these convert between that field and label ids.
SEMAP_FN uint surfel_label_decode(uint stored) { return stored == 0u ? SEMAP_NO_LABEL : stored - 1u; }
SEMAP_FN uint surfel_label_encode(uint label) { return label == SEMAP_NO_LABEL ? 0u : label + 1u; }

#endif

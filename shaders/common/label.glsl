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

// A frame label with this bit set comes from a segment that label propagation split off the
// label its surfels held (segment/label_propagation.hpp LabelSplit): they take it at once, with
// confidence 1, instead of counting their old label's confidence down first.
#define SEMAP_LABEL_REPLACE 0x80000000u

// The label a frame-label pixel offers; SEMAP_NO_LABEL for none or one beyond the table.
SEMAP_FN uint frame_label_id(uint value, uint capacity) {
  const uint l = value & ~SEMAP_LABEL_REPLACE;
  return l < capacity ? l : SEMAP_NO_LABEL;
}

// A surfel's (label, confidence) after observing the frame-label pixel `value`, or, where that
// pixel offers no label, the label `borrowed` from a neighbour (SEMAP_NO_LABEL: none).
SEMAP_FN uvec2 label_observe_frame(uint label, uint confidence, uint value, uint borrowed, uint capacity,
                                   uint max_confidence) {
  const uint own = frame_label_id(value, capacity);
  if (own != SEMAP_NO_LABEL && (value & SEMAP_LABEL_REPLACE) != 0u) return uvec2(own, 1u);
  return label_observe(label, confidence, own != SEMAP_NO_LABEL ? own : borrowed, max_confidence);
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

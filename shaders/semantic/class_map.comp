#version 450
// Each map surfel's class is its label's argmax (paper §III-D): the class map and its
// probability at a pose, from the rendered label map L. Class 0 (unknown) where L is φ or the
// label has no observation yet (Γ = 0).
#include "common/label.glsl"
#include "common/fusion_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer LabelIn { uint label_in[]; };
layout(std430, binding = 1) readonly buffer Probabilities { float probabilities[]; };  // label × N
layout(std430, binding = 2) readonly buffer Confidence { float confidence[]; };        // Γ
layout(std430, binding = 3) writeonly buffer ClassOut { uint class_out[]; };
layout(std430, binding = 4) writeonly buffer ProbOut { float prob_out[]; };
layout(push_constant) uniform Push { LabelRenderParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const uint l = label_in[i];
  uint best = 0u;
  float best_p = 0.0f;
  if (l < p.label_capacity && confidence[l] > 0.0f) {
    for (uint c = 0u; c < p.classes; ++c) {
      const float q = probabilities[l * p.classes + c];
      if (q > best_p) {
        best_p = q;
        best = c;
      }
    }
  }
  class_out[i] = best;
  prob_out[i] = best_p;
}

#version 450
// The per-surfel baseline's class map: each pixel's winning surfel's argmax (0 = unknown where
// no surfel, or where the surfel was never observed: its slot's stamp is not its own).
#include "common/fusion_params.glsl"
#include "common/surfel.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer IndexIn { uint index_in[]; };
layout(std430, binding = 1) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 2) readonly buffer SurfelProb { float surfel_prob[]; };
layout(std430, binding = 3) readonly buffer Stamps { uint stamps[]; };
layout(std430, binding = 4) writeonly buffer ClassOut { uint class_out[]; };
layout(std430, binding = 5) writeonly buffer ProbOut { float prob_out[]; };
layout(push_constant) uniform Push { SurfelClassMapParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const uint s = index_in[i];
  uint best = 0u;
  float best_p = 0.0f;
  if (s < p.surfel_capacity && stamps[s] == surfels[s].label_created.y + 1u)
    for (uint c = 0u; c < p.classes; ++c) {
      const float q = surfel_prob[s * p.classes + c];
      if (q > best_p) {
        best_p = q;
        best = c;
      }
    }
  class_out[i] = best;
  prob_out[i] = best_p;
}

#version 450
// The per-surfel baseline (SemanticFusion): every surfel visible at the current pose (within a
// depth tolerance of the rendered closest depth at its projection) multiplies its N class probabilities by the CNN's
// output at that pixel's cell and renormalises. One invocation per surfel, so each surfel is
// updated once per frame without races. Storage: surfels × N floats, which is what the
// segment-wise method avoids. A slot's stamp (creation frame + 1 of the surfel whose
// probabilities it holds) tells a new surfel in a reused slot from the old one.
#include "common/camera.glsl"
#include "common/fusion.glsl"
#include "common/fusion_params.glsl"
#include "common/surfel.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 1) readonly buffer DepthIn { uint depth_in[]; };  // rendered depth (float bits)
layout(std430, binding = 2) readonly buffer Prob { float prob[]; };  // S̃: N × cells (NCHW)
layout(std430, binding = 3) buffer SurfelProb { float surfel_prob[]; };  // surfel × N
layout(std430, binding = 4) buffer Stamps { uint stamps[]; };
layout(push_constant) uniform Push { SurfelFusionParams p; };

void main() {
  const uint s = gl_GlobalInvocationID.x;
  if (s >= p.surfel_count) return;
  const Surfel surfel = surfels[s];
  const vec3 q = vec3(p.world_to_camera * vec4(vec3(surfel.pos_conf), 1.0f));
  if (q.z <= 0.0f) return;
  const vec2 uv = project(p.intrinsics, q);
  const int x = int(floor(uv.x + 0.5f)), y = int(floor(uv.y + 0.5f));
  if (x < 0 || y < 0 || x >= int(p.width) || y >= int(p.height)) return;
  if (!visible_at(q.z, depth_in[uint(y) * p.width + uint(x)], p.depth_tol_abs, p.depth_tol_rel)) return;
  const uint cells = p.cells_x * p.cells_y;
  const uint cell = min(uint(y) / p.cell, p.cells_y - 1u) * p.cells_x + min(uint(x) / p.cell, p.cells_x - 1u);
  const uint stamp = surfel.label_created.y + 1u;
  float prior = 0.0f;
  if (stamps[s] == stamp)
    for (uint c = 0u; c < p.classes; ++c) prior += surfel_prob[s * p.classes + c];
  float total = 0.0f;
  for (uint c = 0u; c < p.classes; ++c) {
    const float v = bayes_probability(prior > 0.0f ? surfel_prob[s * p.classes + c] : 0.0f, prob[c * cells + cell], prior);
    surfel_prob[s * p.classes + c] = v;
    total += v;
  }
  // Renormalise; a product that underflowed to 0 restarts from this observation.
  for (uint c = 0u; c < p.classes; ++c)
    surfel_prob[s * p.classes + c] = total > 1e-30f ? surfel_prob[s * p.classes + c] / total : prob[c * cells + cell];
  stamps[s] = stamp;
}

#version 450
// Geometric edge map B^g from the frame's vertex and normal maps (common/edges.glsl), over the
// 8-neighbourhood. 1 = edge or invalid, 0 = surface interior.
#include "common/edges.glsl"
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer VertexIn { vec4 vertex_in[]; };
layout(std430, binding = 1) readonly buffer NormalIn { vec4 normal_in[]; };
layout(std430, binding = 2) writeonly buffer EdgeOut { uint edge_out[]; };
layout(push_constant) uniform Push { GeometricEdgeParams p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  if (xy.x >= int(p.width) || xy.y >= int(p.height)) return;
  const uint i = uint(xy.y) * p.width + uint(xy.x);
  const vec4 v = vertex_in[i];
  const vec4 n = normal_in[i];
  vec2 terms = vec2(0.0f);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const ivec2 q = xy + ivec2(dx, dy);
      if ((dx == 0 && dy == 0) || q.x < 0 || q.y < 0 || q.x >= int(p.width) || q.y >= int(p.height)) continue;
      const uint j = uint(q.y) * p.width + uint(q.x);
      terms = max(terms, edge_terms(v, n, vertex_in[j], normal_in[j]));
    }
  edge_out[i] = geometric_edge(v, n, terms, p.tau_concavity, p.tau_dist_base, p.tau_dist_quad);
}

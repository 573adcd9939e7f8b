#version 450
// Geometric edge map B^g from the frame's vertex and normal maps (common/edges.glsl), over the
// 8-neighbourhood. 1 = edge or invalid, 0 = surface interior. Each invocation does PX
// consecutive pixels of a row, so the 3 × (PX + 2) neighbourhood is loaded once for all of them:
// 36 vec4 loads for 4 pixels instead of 72 (on lavapipe a storage-buffer load is a loop over the
// SIMD lanes, and loads are this kernel's cost). The host dispatches ceil(width / PX) columns.
#extension GL_EXT_control_flow_attributes : require
#include "common/texel_reads.glsl"
#include "common/edges.glsl"
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// The variant segment/geometric_edges_texels reads the maps through uniform texel buffers (on
// llvmpipe a texel fetch gathers; the storage form stays for devices with small texel views).
INPUT_VEC4(0, VertexIn, vertex_in);
INPUT_VEC4(1, NormalIn, normal_in);
layout(std430, binding = 2) writeonly buffer EdgeOut { uint edge_out[]; };
layout(push_constant) uniform Push { GeometricEdgeParams p; };

const uint PX = 4u;  // pixels per invocation (engine/segment/geometric_edges.cpp divides by it)

void main() {
  const int w = int(p.width), h = int(p.height);
  const int x0 = int(gl_GlobalInvocationID.x * PX);
  const int y = int(gl_GlobalInvocationID.y);
  if (x0 >= w || y >= h) return;
  // Rows y-1..y+1, columns x0-1..x0+PX, clamped into the image (neighbours outside are skipped).
  vec4 v[3][PX + 2u];
  vec4 n[3][PX + 2u];
  [[unroll]] for (int r = 0; r < 3; ++r) {
    const int row = clamp(y + r - 1, 0, h - 1) * w;
    [[unroll]] for (int c = 0; c < int(PX) + 2; ++c) {
      const uint j = uint(row + clamp(x0 + c - 1, 0, w - 1));
      v[r][c] = LOAD4(vertex_in, j);
      n[r][c] = LOAD4(normal_in, j);
    }
  }
  [[unroll]] for (int k = 0; k < int(PX); ++k) {
    const int x = x0 + k;
    if (x >= w) break;
    const vec4 vc = v[1][k + 1];
    const vec4 nc = n[1][k + 1];
    vec2 terms = vec2(0.0f);
    [[unroll]] for (int dy = -1; dy <= 1; ++dy)
      [[unroll]] for (int dx = -1; dx <= 1; ++dx) {
        const ivec2 q = ivec2(x + dx, y + dy);
        if ((dx == 0 && dy == 0) || q.x < 0 || q.y < 0 || q.x >= w || q.y >= h) continue;
        terms = max(terms, edge_terms(vc, nc, v[dy + 1][k + 1 + dx], n[dy + 1][k + 1 + dx]));
      }
    edge_out[uint(y * w + x)] = geometric_edge(vc, nc, terms, p.tau_concavity, p.tau_dist_base, p.tau_dist_quad);
  }
}

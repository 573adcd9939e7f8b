#version 450
// B = B^g OR B^s (paper eq. 4): the filtered class map upsampled ×cell by nearest neighbour,
// an edge where a pixel's class differs from its right, lower or lower-right neighbour.
// The variant segment/semantic_edges_texels reads both maps through uniform texel buffers (on
// llvmpipe a texel fetch gathers where a storage load runs lane by lane; five loads a pixel).
#include "common/edges.glsl"
#include "common/segment_params.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_UINT(0, GeometricIn, geometric_in);
INPUT_UINT(1, ClassIn, class_in);  // median-filtered S̃^c
layout(std430, binding = 2) writeonly buffer EdgeOut { uint edge_out[]; };
layout(push_constant) uniform Push { SemanticEdgeParams p; };

uint class_at(uint x, uint y) {
  return LOAD1(class_in, min(y / p.cell, p.cells_y - 1u) * p.cells_x + min(x / p.cell, p.cells_x - 1u));
}

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  uint edge = LOAD1(geometric_in, i);
  if (p.use_semantic != 0u) {
    const uint right = xy.x + 1u < p.width ? 1u : 0u;
    const uint down = xy.y + 1u < p.height ? 1u : 0u;
    const uint x1 = min(xy.x + 1u, p.width - 1u), y1 = min(xy.y + 1u, p.height - 1u);
    edge |= semantic_edge(class_at(xy.x, xy.y), class_at(x1, xy.y), class_at(xy.x, y1), class_at(x1, y1), right, down);
  }
  edge_out[i] = edge;
}

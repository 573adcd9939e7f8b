#version 450
// Connected components of the non-edge pixels (4-connectivity), union-find on the device after
// Playne & Hawick 2018, block-based. Pass 1 (this kernel): each workgroup tile (e.g. 8×8)
// solves its own pixels in shared memory — a non-edge pixel unites with its left and upper
// neighbours inside the tile — and writes every pixel's tile-local root as a global pixel
// index. Row-major order inside a tile is the global order, so a local root is the smallest
// pixel index of its tile component. Edge pixels get NO_LABEL. Pass 2 (components_merge)
// joins the tiles along their borders; pass 3 (components_compress) points every pixel at its
// final root.
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer EdgeIn { uint edge_in[]; };
layout(std430, binding = 1) writeonly buffer LabelOut { uint label_out[]; };
layout(push_constant) uniform Push { ComponentParams p; };

const uint NO_LABEL = 0xFFFFFFFFu;
shared uint tile[gl_WorkGroupSize.x * gl_WorkGroupSize.y];

uint find_root(uint a) {
  while (tile[a] != a) a = tile[a];
  return a;
}

void unite(uint a, uint b) {
  bool done = false;
  while (!done) {
    a = find_root(a);
    b = find_root(b);
    if (a < b) {
      const uint old = atomicMin(tile[b], a);
      done = old == b;
      b = old;
    } else if (b < a) {
      const uint old = atomicMin(tile[a], b);
      done = old == a;
      a = old;
    } else {
      done = true;
    }
  }
}

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  const uvec2 local = gl_LocalInvocationID.xy;
  const uint tw = gl_WorkGroupSize.x;
  const uint lane = gl_LocalInvocationIndex;
  const bool inside = xy.x < p.width && xy.y < p.height;
  const uint i = xy.y * p.width + xy.x;
  const bool open = inside && edge_in[i] == 0u;
  tile[lane] = open ? lane : NO_LABEL;
  barrier();
  if (open && local.x > 0u && tile[lane - 1u] != NO_LABEL) unite(lane, lane - 1u);
  barrier();
  if (open && local.y > 0u && tile[lane - tw] != NO_LABEL) unite(lane, lane - tw);
  barrier();
  if (!inside) return;
  uint label = NO_LABEL;
  if (open) {
    const uint root = find_root(lane);
    const uvec2 r = gl_WorkGroupID.xy * gl_WorkGroupSize.xy + uvec2(root % tw, root / tw);
    label = r.y * p.width + r.x;
  }
  label_out[i] = label;
}

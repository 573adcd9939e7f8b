#version 450
// Connected components of the non-edge pixels (4-connectivity), block-based after Playne &
// Hawick 2018. Pass 1 (this kernel): each workgroup tile (e.g. 8×8) labels its own pixels and
// writes every pixel's tile-local root as a global pixel index. Row-major order inside a tile
// is the global order, so a local root is the smallest pixel index of its tile component.
// Edge pixels get NO_LABEL. Pass 2 (components_merge) joins the tiles along their borders;
// pass 3 (components_compress) points every pixel at its final root.
//
// The tile is solved as a bit mask, not by union-find in shared memory: the invocations OR
// their open bits into the tile's mask, then each grows its own bit through the mask by shifts
// until it stops changing, and its root is the lowest bit of what it reached. That is a few
// dozen word operations per step, the same for every lane, where union-find chases pointers
// through shared memory with atomics in data-dependent loops (on a CPU device each lane's
// shared-memory access and atomic runs one at a time: ~8x slower here). A tile is at most
// 8 steps across on average; a snake through it takes up to one step per pixel, still correct.
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer EdgeIn { uint edge_in[]; };
layout(std430, binding = 1) writeonly buffer LabelOut { uint label_out[]; };
layout(push_constant) uniform Push { ComponentParams p; };

const uint NO_LABEL = 0xFFFFFFFFu;
// The tile is 8×8 (the host asks for it: components.cpp), 64 bits in two words.
const uint TW = 8u;
const uint WORDS = 2u;
shared uint open_bits[WORDS];

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  const uint lane = gl_LocalInvocationIndex;
  const bool inside = xy.x < p.width && xy.y < p.height;
  const uint i = xy.y * p.width + xy.x;
  const bool open = inside && edge_in[i] == 0u;
  if (lane < WORDS) open_bits[lane] = 0u;
  barrier();
  if (open) atomicOr(open_bits[lane >> 5], 1u << (lane & 31u));
  barrier();
  if (!inside) return;
  if (!open) {
    label_out[i] = NO_LABEL;
    return;
  }

  // The tile's 8 rows of 8 bits as two words, rows 0-3 in .x and 4-7 in .y.
  const uint first_column = 0x01010101u, last_column = 0x80808080u;
  const uvec2 mask = uvec2(open_bits[0], open_bits[1]);
  uvec2 grown = lane < 32u ? uvec2(1u << lane, 0u) : uvec2(0u, 1u << (lane - 32u));
  for (;;) {
    // Left and right inside a row (never wrapping into the next row), up and down a row,
    // across the two words' boundary rows too.
    const uvec2 g = grown;
    uvec2 n = g | ((g << 1) & ~first_column) | ((g >> 1) & ~last_column) | (g << 8u) | (g >> 8u);
    n.x |= g.y << 24u;
    n.y |= g.x >> 24u;
    grown = n & mask;
    if (grown == g) break;
  }
  const uint root = grown.x != 0u ? uint(findLSB(grown.x)) : 32u + uint(findLSB(grown.y));
  const uvec2 r = gl_WorkGroupID.xy * gl_WorkGroupSize.xy + uvec2(root % TW, root / TW);
  label_out[i] = r.y * p.width + r.x;
}

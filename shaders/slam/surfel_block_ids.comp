#version 450
// The fusion's index map gathered per frame pixel: the ids of the first four occupied index
// pixels of the pixel's index_scale² block (in bit order of its occupancy word, common/surfel_fuse.glsl
// fuse_row_bits; NONE past the last), one uvec4 per frame pixel. slam/surfel_fuse's search then
// reads a candidate's id from these 16 bytes per block (1.2 MB at 320×240) instead of the index
// map (4.9 MB of ids, 9.8 MB of slam/surfel_splat64's packed words), where on lavapipe the loads
// of the search, spread over the whole map, missed the caches; blocks with more than four
// surfels send the search to the index map for the rest. Each occupied index pixel is read once
// here, where the search reads it once for every window it falls in (about six).
// slam/surfel_block_ids_texels reads the index map and the occupancy through texel views.
#include "common/slam_params.glsl"
#include "common/texel_reads.glsl"

#define NONE 0xFFFFFFFFu

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// p.index_scale as a constant (the block's bit arithmetic), and the index map's words per pixel
// (1: the two-pass splat's ids; 2: slam/surfel_splat64's packed words, the id first).
layout(constant_id = 3) const uint SCALE = 4;
layout(constant_id = 4) const uint INDEX_STRIDE = 1;
INPUT_UINT(0, Index, index_in);
INPUT_UINT(1, Occupancy, occupancy);
layout(std430, binding = 2) writeonly buffer BlockIds { uvec4 block_ids[]; };
layout(push_constant) uniform Push { SurfelFuseParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const uint index_width = p.width * SCALE;
  uint bits = LOAD1(occupancy, i);
  uvec4 ids = uvec4(NONE);
  for (uint r = 0u; r < 4u && bits != 0u; ++r) {
    const uint b = uint(findLSB(bits));
    bits &= bits - 1u;
    ids[r] = LOAD1(index_in, ((xy.y * SCALE + b / SCALE) * index_width + xy.x * SCALE + b % SCALE) * INDEX_STRIDE);
  }
  block_ids[i] = ids;
}

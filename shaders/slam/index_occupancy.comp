#version 450
// Which index-map pixels of each frame pixel's index_scale² block hold a surfel, one word per
// frame pixel (common/surfel_fuse.glsl fuse_row_bits), from the ids of the two-pass splat;
// slam/surfel_splat64_occupancy marks the same bits as it draws. slam/surfel_fuse's search then
// loads the ids of occupied pixels only: about one in index_scale² holds a surfel (one index
// pixel per surfel), and on lavapipe every storage-buffer load is a loop over the SIMD lanes,
// so a walk over the whole window (~100 id loads per pixel) was most of the fusion's time.
#include "common/slam_params.glsl"

#define NONE 0xFFFFFFFFu

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// p.index_scale as a constant, so that the block's loops unroll.
layout(constant_id = 3) const uint SCALE = 4;
layout(std430, binding = 0) readonly buffer Index { uint index_in[]; };
layout(std430, binding = 0) readonly buffer Index4 { uvec4 index_in4[]; };  // the same ids as uvec4s
layout(std430, binding = 1) writeonly buffer Occupancy { uint occupancy[]; };
layout(push_constant) uniform Push { SurfelFuseParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint index_width = p.width * SCALE;
  uint bits = 0u;
  for (uint ry = 0u; ry < SCALE; ++ry) {
    const uint row = (xy.y * SCALE + ry) * index_width + xy.x * SCALE;  // first index pixel
    if (SCALE == 4u) {
      const uvec4 q = index_in4[row / 4u];  // the block row, 16-byte aligned: one vector load
      for (uint rx = 0u; rx < 4u; ++rx)
        if (q[rx] != NONE) bits |= 1u << (ry * 4u + rx);
    } else {
      for (uint rx = 0u; rx < SCALE; ++rx)
        if (index_in[row + rx] != NONE) bits |= 1u << (ry * SCALE + rx);
    }
  }
  occupancy[xy.y * p.width + xy.x] = bits;
}

#version 450
// Surfel fusion of one frame (DESIGN.md "Surfel fusion"), two passes over the frame's pixels.
// Mode 0: search the pixel's index_scale² block of the index map (plus SEARCH_MARGIN; only the index
// pixels slam/index_occupancy marks as holding a surfel) for the compatible surfel
// nearest the ray (highest confidence on ties; common/surfel_fuse.glsl), record it and claim it (atomic min of
// the pixel id, so each surfel takes exactly one measurement per frame). Mode 1: the claim's
// winner merges (common/surfel.glsl surfel_merge) and releases the claim; a pixel without a
// surfel appends one through the atomic counter, refused and counted once the capacity is full.
#include "common/texel_reads.glsl"
#include "common/filter.glsl"
#include "common/slam_params.glsl"
#include "common/surfel.glsl"
#include "common/surfel_fuse.glsl"

#define NONE 0xFFFFFFFFu
#define REFUSED 2u

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// Index-map pixels searched beyond the pixel's own index_scale² block on each side. Surfels
// project one index pixel each, so after the camera moves a pixel's own block is often empty
// while its surfel sits just across the border: without a margin ~40% of every frame's pixels
// appended duplicates instead of merging (measured on a synthetic room at ground-truth poses).
layout(constant_id = 3) const int SEARCH_MARGIN = 2;
// Words per index-map pixel: 1 (the two-pass splat's ids) or 2 (slam/surfel_splat64's packed
// words: the id, then the depth bits, as a little-endian 64-bit word).
layout(constant_id = 4) const uint INDEX_STRIDE = 1;
// The read-only inputs: through uniform texel buffers in slam/surfel_fuse_texels (on llvmpipe a
// texel fetch gathers, a storage-buffer load loops over the SIMD lanes), through storage buffers
// here, the variant for devices whose texel views cannot span them (gpu::texels_fit).
INPUT_VEC4(0, FrameVertices, frame_vertices);
INPUT_VEC4(1, FrameNormals, frame_normals);
INPUT_UINT(2, FrameColor, frame_color);
INPUT_UINT(3, Index, index_in);
INPUT_UINT(8, Occupancy, occupancy);        // slam/index_occupancy
INPUT_VEC4(9, SurfelRows, surfel_rows_in);  // binding 4's surfels, four vec4 rows each
layout(std430, binding = 4) buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 5) buffer Counters { uint counters[]; };
layout(std430, binding = 6) buffer Claims { uint claims[]; };
layout(std430, binding = 7) buffer Association { uint association[]; };
layout(push_constant) uniform Push { SurfelFuseParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const vec4 v = LOAD4(frame_vertices, i);
  const vec4 n = LOAD4(frame_normals, i);
  const FusePixel f = fuse_pixel(v, n, p);
  if (p.mode == 0u) {
    uint best = NONE;
    if (f.valid) {
      float best_conf = -1.0f;
      float best_d2 = 0.0f;
      const FuseWindow w = fuse_window(xy, p, SEARCH_MARGIN);
      // The occupancy of the (up to) 3×3 blocks the window spans (the host keeps the margin
      // within one block), then the occupied index pixels row by row: one loop whose trip count
      // is this pixel's candidates plus its window rows, so the SIMD lanes run the longest
      // lane's list instead of every window position that any lane has a surfel at.
      const int scale = int(p.index_scale);
      const int bx0 = w.lo.x / scale, by0 = w.lo.y / scale;
      uint m[9];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          const int bx = bx0 + c, by = by0 + r;
          m[r * 3 + c] = bx < int(p.width) && by < int(p.height) ? LOAD1(occupancy, uint(by) * p.width + uint(bx)) : 0u;
        }
      int iy = w.lo.y;  // in block row by0
      uint bits = fuse_row_bits(w, iy, scale, m[0], m[1], m[2]);
      while (true) {
        if (bits == 0u) {
          if (++iy >= w.hi.y) break;
          const int r = iy / scale - by0;
          bits = r == 0 ? fuse_row_bits(w, iy, scale, m[0], m[1], m[2])
                        : (r == 1 ? fuse_row_bits(w, iy, scale, m[3], m[4], m[5])
                                  : fuse_row_bits(w, iy, scale, m[6], m[7], m[8]));
          continue;
        }
        const int k = findLSB(bits);
        bits &= bits - 1u;
        const uint id = LOAD1(index_in, uint(iy * w.width + w.lo.x + k) * INDEX_STRIDE);
        // The search reads a candidate's position and normal rows only.
        const Surfel s = surfel_rows(LOAD4(surfel_rows_in, id * 4u), LOAD4(surfel_rows_in, id * 4u + 1u), vec4(0.0f));
        if (!surfel_compatible(s, f.p, f.n, f.cam, f.max_diff, p.min_normal_cos)) continue;
        const float d2 = surfel_ray_distance2(s, f.p, f.cam);
        if (fuse_prefers(best != NONE, d2, s.pos_conf.w, best_d2, best_conf)) {
          best = id;
          best_conf = s.pos_conf.w;
          best_d2 = d2;
        }
      }
      if (best != NONE) atomicMin(claims[best], i);
    }
    association[i] = best;
    return;
  }
  if (!f.valid) return;
  const uint best = association[i];
  const vec3 rgb = fuse_rgb(LOAD1(frame_color, i));
  const float alpha = surfel_alpha(float(xy.x), float(xy.y), float(p.width), float(p.height), p.sigma);
  const float radius = surfel_radius(v.z, p.intrinsics.x, n.z);
  if (best != NONE) {
    if (claims[best] != i) return;  // another pixel of this frame updates that surfel
    surfels[best] = surfel_merge(surfels[best], f.p, f.n, rgb, radius, alpha, p.frame, p.coarsen_ratio);
    claims[best] = NONE;  // released for the next frame (losers compare with their own id, never NONE)
    return;
  }
  const uint slot = atomicAdd(counters[p.count_slot], 1u);
  if (slot >= p.capacity) {
    atomicAdd(counters[p.count_slot], NONE);  // undo: the count stays at the capacity
    atomicAdd(counters[REFUSED], 1u);
    return;
  }
  surfels[slot] = surfel_new(f.p, f.n, rgb, radius, alpha, p.frame);
}

#version 450
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
// Surfel fusion of one frame (DESIGN.md "Surfel fusion"), two passes over the frame's pixels.
// Mode 0: search the pixel's index_scale² block of the index map (plus SEARCH_MARGIN; only the index
// pixels slam/index_occupancy marks as holding a surfel) for the compatible surfel
// nearest the ray (highest confidence on ties; common/surfel_fuse.glsl), record it and claim it (atomic min of
// the pixel id, so each surfel takes exactly one measurement per frame; the host resets the
// claims of the live surfels before this pass). Mode 1: the claim's winner merges
// (common/surfel.glsl surfel_merge: the position, normal and colour rows; the label row stays);
// the pixels without a surfel append one, each subgroup taking its slots from the atomic counter
// at once, refused and counted once the capacity is full.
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
// Mode 1 reads what mode 0 wrote into bindings 6 and 7 through these (the same buffers).
INPUT_UINT(10, AssociationIn, association_in);
INPUT_UINT(11, ClaimsIn, claims_in);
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
      // within one block), then the occupied index pixels in row-major order: one loop whose trip
      // count is this pixel's candidates plus its window's words of rows, so the SIMD lanes run
      // the longest lane's list instead of every window position that any lane has a surfel at.
      const int scale = int(p.index_scale);
      const int bx0 = w.lo.x / scale, by0 = w.lo.y / scale;
      uint m[9];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          const int bx = bx0 + c, by = by0 + r;
          m[r * 3 + c] = bx < int(p.width) && by < int(p.height) ? LOAD1(occupancy, uint(by) * p.width + uint(bx)) : 0u;
        }
      // The window's rows as bits, as many whole rows per word as fit (row r0 + k / ww, column
      // k % ww at bit k): a word is built when the last one is used up, so the loop runs once per
      // candidate and once per word (4 for a 10×10 window) rather than once per row.
      const int ww = w.hi.x - w.lo.x;
      const int rows_per_word = 32 / ww;
      const float inv_ww = 1.0f / float(ww);
      int next_row = w.lo.y;  // the first row not yet in a word
      int r0 = w.lo.y;        // the current word's first row
      uint bits = 0u;
      while (true) {
        if (bits == 0u) {
          if (next_row >= w.hi.y) break;
          r0 = next_row;
          const int last = min(next_row + rows_per_word, w.hi.y);
          for (int iy = next_row; iy < last; ++iy) {
            const int r = iy / scale - by0;
            const uint row = r == 0 ? fuse_row_bits(w, iy, scale, m[0], m[1], m[2])
                                    : (r == 1 ? fuse_row_bits(w, iy, scale, m[3], m[4], m[5])
                                              : fuse_row_bits(w, iy, scale, m[6], m[7], m[8]));
            bits |= row << uint((iy - next_row) * ww);
          }
          next_row = last;
          continue;
        }
        const int k = findLSB(bits);
        bits &= bits - 1u;
        const int dy = int((float(k) + 0.5f) * inv_ww);  // k / ww, exact for k < 32
        const int iy = r0 + dy, ix = w.lo.x + k - dy * ww;
        const uint id = LOAD1(index_in, uint(iy * w.width + ix) * INDEX_STRIDE);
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
  const uint best = LOAD1(association_in, i);
  const vec3 rgb = fuse_rgb(LOAD1(frame_color, i));
  const float alpha = surfel_alpha(float(xy.x), float(xy.y), float(p.width), float(p.height), p.sigma);
  const float radius = surfel_radius(v.z, p.intrinsics.x, n.z);
  if (best != NONE) {
    if (LOAD1(claims_in, best) != i) return;  // another pixel of this frame updates that surfel
    const Surfel s = surfel_rows(LOAD4(surfel_rows_in, best * 4u), LOAD4(surfel_rows_in, best * 4u + 1u),
                                 LOAD4(surfel_rows_in, best * 4u + 2u));
    const Surfel o = surfel_merge(s, f.p, f.n, rgb, radius, alpha, p.frame, p.coarsen_ratio);
    surfels[best].pos_conf = o.pos_conf;
    surfels[best].normal_radius = o.normal_radius;
    surfels[best].color_time = o.color_time;
    return;
  }
  // The appending pixels of this subgroup take consecutive slots with one atomic add (the
  // elected lane's; subgroupMax hands its result to the others, which hold 0).
  const uint rank = subgroupExclusiveAdd(1u), appending = subgroupAdd(1u);
  uint base = 0u;
  if (subgroupElect()) base = atomicAdd(counters[p.count_slot], appending);
  base = subgroupMax(base);
  const uint slot = base + rank;
  // Past the capacity: undone and counted, so the count stays at the capacity.
  const uint refused = subgroupAdd(slot >= p.capacity ? 1u : 0u);
  if (refused > 0u && subgroupElect()) {
    atomicAdd(counters[p.count_slot], 0u - refused);
    atomicAdd(counters[REFUSED], refused);
  }
  if (slot < p.capacity) surfels[slot] = surfel_new(f.p, f.n, rgb, radius, alpha, p.frame);
}

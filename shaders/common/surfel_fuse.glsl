// The per-pixel steps of slam/surfel_fuse (DESIGN.md "Surfel fusion"), shared by the kernel and
// its CPU reference (engine/slam/surfel_map.cpp): the pixel's measurement in world coordinates,
// the index-map window its association searches, and which of two candidates it prefers. The
// search loop over the index map and the claims stay in the shader (they read buffers and use
// atomics); the reference walks the same window with the same functions.
#ifndef SEMAP_COMMON_SURFEL_FUSE_GLSL
#define SEMAP_COMMON_SURFEL_FUSE_GLSL
#include "common/slam_params.glsl"
#include "common/surfel.glsl"

// One input pixel as association and merging see it.
struct FusePixel {
  bool valid;      // the pixel has both a vertex and a normal
  vec3 p;          // world position
  vec3 n;          // world normal
  vec3 cam;        // camera centre in the world: the viewing ray runs from it through p
  float max_diff;  // largest along-ray distance of a compatible surfel (grows with depth)
};

SEMAP_FN FusePixel fuse_pixel(vec4 v, vec4 n, SurfelFuseParams p) {
  FusePixel f;
  f.valid = v.w != 0.0f && n.w != 0.0f;
  f.p = vec3(p.camera_to_world * vec4(vec3(v), 1.0f));
  f.n = mat3(p.camera_to_world) * vec3(n);
  f.cam = vec3(p.camera_to_world[3]);
  f.max_diff = p.max_depth_diff + p.depth_diff_rel * v.z;
  return f;
}

// Index-map pixels [lo, hi) searched for pixel xy: its index_scale² block plus `margin` on each
// side, clipped to the index map, which is `width` pixels wide.
struct FuseWindow {
  ivec2 lo;
  ivec2 hi;
  int width;
};

SEMAP_FN FuseWindow fuse_window(uvec2 xy, SurfelFuseParams p, int margin) {
  FuseWindow w;
  w.width = int(p.width * p.index_scale);
  const int height = int(p.height * p.index_scale);
  w.lo = ivec2(max(int(xy.x * p.index_scale) - margin, 0), max(int(xy.y * p.index_scale) - margin, 0));
  w.hi = ivec2(min(int((xy.x + 1u) * p.index_scale) + margin, w.width),
               min(int((xy.y + 1u) * p.index_scale) + margin, height));
  return w;
}

// The index-map occupancy slam/index_occupancy writes: one word per frame pixel, bit
// ry·scale + rx set where index pixel (rx, ry) of the pixel's scale² block holds a surfel. A
// window (margin ≤ scale) then spans at most 3×3 blocks, and its row iy, as bits (bit k: index
// column w.lo.x + k), is taken from the three occupancy words m0..m2 of block row iy / scale,
// block columns bx0 = w.lo.x / scale, bx0 + 1, bx0 + 2 (0 for a block past the frame). The
// search then visits only the occupied index pixels, in the same row-major order as a walk over
// the whole window, so it picks the same surfel.
SEMAP_FN uint fuse_row_bits(FuseWindow w, int iy, int scale, uint m0, uint m1, uint m2) {
  const int ry = iy - (iy / scale) * scale;
  const uint row_mask = (1u << uint(scale)) - 1u;
  const int first = (w.lo.x / scale) * scale - w.lo.x;  // window column of block bx0's first pixel (<= 0)
  uint bits = 0u;
  for (int c = 0; c < 3; ++c) {
    const uint m = c == 0 ? m0 : (c == 1 ? m1 : m2);
    const uint r = (m >> uint(ry * scale)) & row_mask;
    const int shift = first + c * scale;
    bits |= shift >= 0 ? (r << uint(shift)) : (r >> uint(-shift));
  }
  return bits & ((1u << uint(w.hi.x - w.lo.x)) - 1u);
}

// Whether a compatible candidate at squared ray distance d2 with confidence conf beats the best
// so far. Nearest the viewing ray first, then the highest confidence: with the search margin a
// pixel also sees its neighbours' surfels, and preferring confidence there would hand a
// measurement to the neighbour nearer the image centre (larger α) instead of the surfel it lies on.
SEMAP_FN bool fuse_prefers(bool have_best, float d2, float conf, float best_d2, float best_conf) {
  return !have_best || d2 < best_d2 || (d2 == best_d2 && conf > best_conf);
}

// Colour of an RGBA8 word (r in the low byte) in [0, 1].
SEMAP_FN vec3 fuse_rgb(uint rgba) {
  return vec3(float(rgba & 0xFFu), float((rgba >> 8u) & 0xFFu), float((rgba >> 16u) & 0xFFu)) / 255.0f;
}

#endif

// The 2× pyramid rule for vertex maps, shared by slam/vertex_pyramid and its CPU reference.
//
// Coarse levels average 3D points, not depths. Averaging the depths of a block and
// back-projecting the mean through the block centre puts the point off the surface wherever
// block pixels are left out (depth edges, grazing surfaces, noise), and left out one-sidedly
// when the block's top-left pixel is the reference: on this project's rooms that displaced
// level-2 points by centimetres on floors and ceilings and pulled the coarse tracking levels
// ~9 mm away from the true pose on noise-free frames (benchmarks/RESULTS.md, SLAM). A mean of
// points of one surface lies on it (exactly, for a plane), wherever they are in the block.
#ifndef SEMAP_COMMON_PYRAMID_GLSL
#define SEMAP_COMMON_PYRAMID_GLSL
#include "common/shared.glsl"

// Sum of |z - z_k| over the valid block depths: the block's median depth minimises it.
SEMAP_FN float pyramid_spread(float z, vec4 zs, vec4 valid) {
  return valid.x * abs(z - zs.x) + valid.y * abs(z - zs.y) + valid.z * abs(z - zs.z) + valid.w * abs(z - zs.w);
}

// One vertex of the next level from a 2×2 block (w = 1 valid, 0 invalid): the mean of the valid
// block vertices within max_diff · max(z_ref, 1 m) in depth of z_ref, the block's median depth
// (the valid depth closest to all others, so no block position is favoured), so a block across
// a depth edge keeps the side most of it lies on. Invalid when the whole block is.
SEMAP_FN vec4 pyramid_vertex(vec4 a, vec4 b, vec4 c, vec4 d, float max_diff) {
  const vec4 zs = vec4(a.z, b.z, c.z, d.z);
  const vec4 valid = vec4(a.w != 0.0f ? 1.0f : 0.0f, b.w != 0.0f ? 1.0f : 0.0f, c.w != 0.0f ? 1.0f : 0.0f,
                          d.w != 0.0f ? 1.0f : 0.0f);
  float z_ref = 0.0f;
  float best = 3.0e38f;
  if (valid.x != 0.0f && pyramid_spread(zs.x, zs, valid) < best) { z_ref = zs.x; best = pyramid_spread(zs.x, zs, valid); }
  if (valid.y != 0.0f && pyramid_spread(zs.y, zs, valid) < best) { z_ref = zs.y; best = pyramid_spread(zs.y, zs, valid); }
  if (valid.z != 0.0f && pyramid_spread(zs.z, zs, valid) < best) { z_ref = zs.z; best = pyramid_spread(zs.z, zs, valid); }
  if (valid.w != 0.0f && pyramid_spread(zs.w, zs, valid) < best) { z_ref = zs.w; best = pyramid_spread(zs.w, zs, valid); }
  if (z_ref <= 0.0f) return vec4(0.0f);
  const float limit = max_diff * max(z_ref, 1.0f);
  vec3 sum = vec3(0.0f);
  float n = 0.0f;
  if (valid.x != 0.0f && abs(zs.x - z_ref) <= limit) { sum += vec3(a); n += 1.0f; }
  if (valid.y != 0.0f && abs(zs.y - z_ref) <= limit) { sum += vec3(b); n += 1.0f; }
  if (valid.z != 0.0f && abs(zs.z - z_ref) <= limit) { sum += vec3(c); n += 1.0f; }
  if (valid.w != 0.0f && abs(zs.w - z_ref) <= limit) { sum += vec3(d); n += 1.0f; }
  return vec4(sum / n, 1.0f);
}

#endif

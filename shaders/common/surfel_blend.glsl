// Blended model pixels (slam/surfel_blend, slam/surfel_resolve). Nearest-wins rendering
// draws, of the several noisy surfels of one surface that fall on a pixel, the one nearest to the
// camera: a bias towards the camera that grows with the noise and with the number of surfels per
// pixel, so it changes as the camera moves away or closer. A blended pixel instead averages, over
// every surfel whose centre lies within a depth window behind the closest one, the depth where
// the pixel's ray meets the surfel's plane and the surfel's normal, weighted by confidence.
// Shares are fixed-point integers so that any device can sum them with atomicAdd (float atomics
// are an optional Vulkan feature). Bounds: a depth share is at most 3·rel·z / blend_depth_unit
// (2.4e4 for rel = 0.01 at 8 m) times a weight of at most 1000, so the sums stay inside 32 bits
// for up to 80 surfels on one pixel; model maps for tracking splat single pixels, a handful each.
#ifndef SEMAP_COMMON_SURFEL_BLEND_GLSL
#define SEMAP_COMMON_SURFEL_BLEND_GLSL
#include "common/camera.glsl"

const float blend_depth_unit = 1e-5f;   // metres per unit of a depth share
const float blend_normal_unit = 1e-4f;  // per unit of a normal share
const uint blend_stride = 5u;           // ints per pixel: depth, normal x, y, z, weight

// Whether a surfel centre at camera depth z takes part in the pixel whose closest centre is z_min.
SEMAP_FN bool in_blend_window(float z, float z_min, float rel) {
  return z <= z_min + rel * z_min;
}

// Depth at which pixel (x, y)'s ray meets the plane through pc with normal nc (camera space);
// the centre's own depth where the ray grazes the plane, and never far outside the window.
SEMAP_FN float ray_plane_depth(vec4 k, float x, float y, vec3 pc, vec3 nc, float z_min, float rel) {
  const vec3 ray = back_project(k, x, y, 1.0f);  // z = 1: the ray parameter is the depth
  const float facing = dot(nc, ray);
  float z = pc.z;
  if (abs(facing) > 0.2f * length(ray)) z = dot(nc, pc) / facing;
  return clamp(z, z_min - rel * z_min, z_min + 2.0f * rel * z_min);
}

SEMAP_FN int blend_weight(float confidence) {
  return int(clamp(confidence, 0.1f, 100.0f) * 10.0f + 0.5f);  // 1 .. 1000
}

// One surfel's share (depth offset from z_min, normal), already multiplied by its weight w.
SEMAP_FN ivec4 blend_share(float z_hit, float z_min, vec3 nc, int w) {
  return ivec4(int(round((z_hit - z_min) / blend_depth_unit)) * w, int(round(nc.x / blend_normal_unit)) * w,
               int(round(nc.y / blend_normal_unit)) * w, int(round(nc.z / blend_normal_unit)) * w);
}

// The blended camera-space vertex of pixel (x, y) from its summed shares and weight (> 0).
SEMAP_FN vec3 blended_vertex(vec4 k, float x, float y, float z_min, int depth_sum, int weight_sum) {
  return back_project(k, x, y, z_min + blend_depth_unit * (float(depth_sum) / float(weight_sum)));
}

SEMAP_FN vec3 blended_normal(ivec3 normal_sum) {
  return normalize(vec3(normal_sum));
}

#endif

// Pinhole intrinsics as the kernels take them: vec4(fx, fy, cx, cy) for one pyramid level.
#ifndef SEMAP_COMMON_CAMERA_GLSL
#define SEMAP_COMMON_CAMERA_GLSL
#include "common/shared.glsl"

// Back-projection v(u) = d · K⁻¹ [u, 1] of pixel (x, y) at depth d (DESIGN.md "Preprocessing").
SEMAP_FN vec3 back_project(vec4 intrinsics, float x, float y, float d) {
  return vec3((x - intrinsics.z) * d / intrinsics.x, (y - intrinsics.w) * d / intrinsics.y, d);
}

// Projection of a camera-space point to continuous pixel coordinates.
SEMAP_FN vec2 project(vec4 intrinsics, vec3 p) {
  return vec2(intrinsics.x * p.x / p.z + intrinsics.z, intrinsics.y * p.y / p.z + intrinsics.w);
}

// Intrinsics of the next pyramid level (half resolution, pixel centres at integer coordinates).
SEMAP_FN vec4 half_intrinsics(vec4 k) {
  return vec4(0.5f * k.x, 0.5f * k.y, 0.5f * (k.z + 0.5f) - 0.5f, 0.5f * (k.w + 0.5f) - 0.5f);
}

#endif

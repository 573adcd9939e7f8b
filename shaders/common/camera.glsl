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

// Whether a point at camera depth z is visible against the rendered (closest) depth at its
// pixel: within tol_abs + tol_rel · z behind it. rendered_bits: float bits, 0xFFFFFFFF empty.
SEMAP_FN bool visible_at(float z, uint rendered_bits, float tol_abs, float tol_rel) {
  if (rendered_bits == 0xFFFFFFFFu) return false;
  return z <= uintBitsToFloat(rendered_bits) + tol_abs + tol_rel * z;
}

// Whether a point at camera depth z lies on the surface rendered at a pixel: within
// tol_abs + tol_rel · z of it, in front or behind. rendered_bits as for visible_at.
SEMAP_FN bool on_rendered_surface(float z, uint rendered_bits, float tol_abs, float tol_rel) {
  if (rendered_bits == 0xFFFFFFFFu) return false;
  return abs(z - uintBitsToFloat(rendered_bits)) <= tol_abs + tol_rel * z;
}

// Intrinsics of the next pyramid level (half resolution, pixel centres at integer coordinates).
SEMAP_FN vec4 half_intrinsics(vec4 k) {
  return vec4(0.5f * k.x, 0.5f * k.y, 0.5f * (k.z + 0.5f) - 0.5f, 0.5f * (k.w + 0.5f) - 0.5f);
}

#endif

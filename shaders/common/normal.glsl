// Normal from central differences of the vertex map (DESIGN.md "Preprocessing"), facing the
// camera. Vertices carry w = 1 when valid, 0 when not; the result has w = 1 when valid.
#ifndef SEMAP_COMMON_NORMAL_GLSL
#define SEMAP_COMMON_NORMAL_GLSL
#include "common/shared.glsl"

SEMAP_FN vec4 normal_from_neighbours(vec4 left, vec4 right, vec4 up, vec4 down) {
  if (left.w == 0.0f || right.w == 0.0f || up.w == 0.0f || down.w == 0.0f) return vec4(0.0f);
  const vec3 dx = vec3(right) - vec3(left);
  const vec3 dy = vec3(down) - vec3(up);
  // Image x right, y down, z forward: dy × dx points back towards the camera.
  const vec3 n = cross(dy, dx);
  const float len = length(n);
  if (!(len > 1e-12f)) return vec4(0.0f);
  return vec4(n / len, 1.0f);
}

#endif

// Ray casting of synthetic rooms: the geometry pass (nearest surface per pixel) of the synthetic
// renderer as a brute-force compute kernel, shared with its CPU reference. Kept to measure the
// device path against the CPU rasteriser (engine/io/synth_render.cpp), which is what `semap
// synth` uses.
#ifndef SEMAP_COMMON_SYNTH_RAYCAST_GLSL
#define SEMAP_COMMON_SYNTH_RAYCAST_GLSL
#include "common/shared.glsl"

struct SynthTriangle {
  vec4 a;  // xyz corner, w = index of the room face the triangle belongs to
  vec4 b;
  vec4 c;
};

struct RaycastParams {
  vec4 cam_x;       // camera-to-world rotation columns (camera x right, y down, z forward)
  vec4 cam_y;
  vec4 cam_z;
  vec4 eye;         // camera centre in the world
  vec4 intrinsics;  // fx, fy, cx, cy
  uint width;
  uint height;
  uint triangles;
  uint pad0;
};

// Moller-Trumbore: distance along d to the front side of triangle (a, b, c), counter-clockwise
// seen from the front, or -1 when the ray misses it or meets its back.
SEMAP_FN float ray_triangle(vec3 o, vec3 d, vec3 a, vec3 b, vec3 c) {
  const vec3 e1 = b - a;
  const vec3 e2 = c - a;
  const vec3 p = cross(d, e2);
  const float det = dot(e1, p);
  if (det <= 1e-12f) return -1.0f;  // det = -dot(d, e1 x e2): positive only for front faces
  const float inv = 1.0f / det;
  const vec3 s = o - a;
  const float u = dot(s, p) * inv;
  if (u < 0.0f || u > 1.0f) return -1.0f;
  const vec3 q = cross(s, e1);
  const float v = dot(d, q) * inv;
  if (v < 0.0f || u + v > 1.0f) return -1.0f;
  const float t = dot(e2, q) * inv;
  return t > 0.0f ? t : -1.0f;
}

// World direction of pixel (x, y) scaled so that its camera-space z is 1: the hit distance along
// it is the depth.
SEMAP_FN vec3 pixel_ray(RaycastParams p, float x, float y) {
  const float rx = (x - p.intrinsics.z) / p.intrinsics.x;
  const float ry = (y - p.intrinsics.w) / p.intrinsics.y;
  return rx * vec3(p.cam_x) + ry * vec3(p.cam_y) + vec3(p.cam_z);
}

#endif

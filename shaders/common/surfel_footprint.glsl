// Where a surfel lands when the map is drawn (slam/surfel_splat, slam/surfel_blend and their CPU
// references in engine/slam/surfel_map.cpp): the pixels around its projected centre within its
// disc's projected radius, capped at max_footprint pixels (0: the centre pixel alone).
#ifndef SEMAP_COMMON_SURFEL_FOOTPRINT_GLSL
#define SEMAP_COMMON_SURFEL_FOOTPRINT_GLSL
#include "common/camera.glsl"
#include "common/slam_params.glsl"
#include "common/surfel.glsl"

struct SplatFootprint {
  vec3 pc;       // camera-space centre
  vec3 nc;       // camera-space normal
  ivec2 centre;  // pixel of the centre
  float r_px;    // disc radius in pixels, capped
  int reach;     // pixels to look at on each side of the centre (disc_reach)
  bool drawn;    // false below min_conf, outside [near_m, far_m] or seen from behind
};

// The largest k with k² ≤ r² + 0.25: splat_covers takes no pixel further than that from the
// centre in x or y, so the loops over a footprint stop there (ceil(r) visited a 5×5 square to
// cover the 9 pixels of a 1.5-pixel disc).
SEMAP_FN int disc_reach(float r_px) {
  const float limit = r_px * r_px + 0.25f;
  int k = int(sqrt(limit));
  if (float((k + 1) * (k + 1)) <= limit) k = k + 1;
  if (k > 0 && float(k * k) > limit) k = k - 1;
  return k;
}

SEMAP_FN SplatFootprint splat_footprint(Surfel s, SurfelRenderParams p) {
  SplatFootprint f;
  f.pc = vec3(p.world_to_camera * vec4(vec3(s.pos_conf), 1.0f));
  f.nc = mat3(p.world_to_camera) * vec3(s.normal_radius);
  // A back face was seen from its other side.
  f.drawn = s.pos_conf.w >= p.min_conf && f.pc.z >= p.near_m && f.pc.z <= p.far_m && dot(f.nc, f.pc) <= 0.0f;
  f.centre = ivec2(0);
  f.r_px = 0.0f;
  f.reach = 0;
  if (f.drawn) {  // only then is the projection finite
    const vec2 uv = project(p.intrinsics, f.pc);
    f.centre = ivec2(floor(uv + 0.5f));
    f.r_px = min(p.max_footprint, s.normal_radius.w * p.intrinsics.x / f.pc.z);
    f.reach = p.max_footprint > 0.0f ? disc_reach(f.r_px) : 0;
  }
  return f;
}

// Whether the footprint covers pixel centre + (dx, dy), |dx|, |dy| ≤ reach, of a width × height image.
SEMAP_FN bool splat_covers(SplatFootprint f, int dx, int dy, uint width, uint height) {
  const ivec2 q = f.centre + ivec2(dx, dy);
  if (q.x < 0 || q.y < 0 || q.x >= int(width) || q.y >= int(height)) return false;
  return f.reach == 0 || float(dx * dx + dy * dy) <= f.r_px * f.r_px + 0.25f;
}

#endif

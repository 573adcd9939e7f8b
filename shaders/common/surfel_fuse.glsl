// The per-surfel and per-pixel steps of the surfel fusion (DESIGN.md "Surfel fusion":
// slam/surfel_associate, then slam/surfel_fuse), shared by the kernels and their CPU reference
// (engine/slam/surfel_map.cpp): where a surfel lands, which pixels it may take a measurement from
// and at what distance, and the pixel's measurement in world coordinates. The atomics that pick
// each pixel's surfel and each surfel's pixel stay in the shaders; the reference takes the same
// minima with the same functions.
#ifndef SEMAP_COMMON_SURFEL_FUSE_GLSL
#define SEMAP_COMMON_SURFEL_FUSE_GLSL
#include "common/slam_params.glsl"
#include "common/surfel.glsl"
#include "common/surfel_footprint.glsl"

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

// Association runs from the surfels to the pixels (slam/surfel_associate): each surfel in view
// offers itself to the frame pixels whose window holds the index pixel it lands on, where the
// index grid is the frame at index_scale times its resolution and a pixel's window is its
// index_scale² block plus a margin. The margin matters: surfels land on one index pixel each, so
// after the camera moves a pixel's own block is often empty while its surfel sits just across the
// border (without it ~40% of every frame's pixels appended duplicates instead of merging, measured
// on a synthetic room at ground-truth poses).

// Where a surfel lands: its camera-space centre and normal, and its index pixel q. Not drawn:
// outside [near_m, far_m], seen from behind, or off the grid (common/surfel_footprint.glsl, as
// the map's renderings decide it).
struct FuseLanding {
  bool drawn;
  ivec2 q;
  vec3 pc;
  vec3 nc;
};

SEMAP_FN FuseLanding fuse_landing(Surfel s, SurfelAssociateParams p) {
  SurfelRenderParams r;
  r.world_to_camera = p.world_to_camera;
  r.intrinsics = p.index_intrinsics;
  r.width = p.width * p.index_scale;
  r.height = p.height * p.index_scale;
  r.capacity = p.capacity;
  r.count_slot = p.count_slot;
  r.min_conf = 0.0f;  // every surfel, whatever its confidence
  r.near_m = p.near_m;
  r.far_m = p.far_m;
  r.mode = 0u;
  r.max_footprint = 0.0f;  // its centre alone
  r.blend_rel = 0.0f;
  r.second_min_conf = 0.0f;
  r.second_footprint = -1.0f;
  const SplatFootprint f = splat_footprint(s, r);
  FuseLanding l;
  l.drawn = f.drawn && splat_covers(f, 0, 0, r.width, r.height);
  l.q = f.centre;
  l.pc = f.pc;
  l.nc = f.nc;
  return l;
}

// The frame pixels [lo, hi] (inclusive, clipped to the frame) whose window holds index pixel q:
// x·scale − margin ≤ q.x < (x + 1)·scale + margin, the same in y; at most 3 per axis since the
// margin is at most the scale. q − margin ≥ −scale, so the lower bound's division is shifted by
// one block to keep its numerator non-negative (integer division truncates towards zero).
struct FuseCandidates {
  ivec2 lo;
  ivec2 hi;
};

SEMAP_FN FuseCandidates fuse_candidates(ivec2 q, int scale, int margin, uint width, uint height) {
  FuseCandidates c;
  const ivec2 lo = (q - ivec2(margin - scale)) / scale - ivec2(1);
  const ivec2 hi = (q + ivec2(margin)) / scale;
  c.lo = max(lo, ivec2(0));
  c.hi = min(hi, ivec2(int(width) - 1, int(height) - 1));
  return c;
}

// A surfel's claim on a pixel with camera-space vertex v and normal n (w = 0: none): its squared
// distance from the pixel's viewing ray where it is compatible (depth along the ray within
// max_depth_diff + depth_diff_rel · depth, normals within min_normal_cos), −1 where it is not.
// Everything in the camera's frame (the ray starts at the origin). Each pixel keeps the surfel
// with the least distance, the lower grid pixel on ties: with the margin a pixel also sees its
// neighbours' surfels, and the distance hands it the surfel it lies on rather than a neighbour's.
SEMAP_FN float fuse_claim_distance2(FuseLanding l, vec4 v, vec4 n, float max_depth_diff, float depth_diff_rel,
                                    float min_normal_cos) {
  if (v.w == 0.0f || n.w == 0.0f) return -1.0f;
  Surfel c;  // the surfel's centre and normal in the camera's frame, all the two tests read
  c.pos_conf = vec4(l.pc, 0.0f);
  c.normal_radius = vec4(l.nc, 0.0f);
  c.color_time = vec4(0.0f);
  c.label_created = uvec4(0u);
  const vec3 origin = vec3(0.0f);
  if (!surfel_compatible(c, vec3(v), vec3(n), origin, max_depth_diff + depth_diff_rel * v.z, min_normal_cos))
    return -1.0f;
  return surfel_ray_distance2(c, vec3(v), origin);
}

// Colour of an RGBA8 word (r in the low byte) in [0, 1].
SEMAP_FN vec3 fuse_rgb(uint rgba) {
  return vec3(float(rgba & 0xFFu), float((rgba >> 8u) & 0xFFu), float((rgba >> 16u) & 0xFFu)) / 255.0f;
}

#endif

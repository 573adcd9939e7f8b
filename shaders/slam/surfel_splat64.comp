#version 450
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
// slam/surfel_splat in one pass, on devices with 64-bit buffer atomics: every pixel a surfel
// covers takes the atomic minimum of (depth bits << 32 | surfel id), so the closest surfel wins
// and the lowest id among equal depths, the same winner as the two passes of slam/surfel_splat
// (positive floats order as their bit patterns). Empty pixels keep all ones. The packed words
// are split into a target's depth and index by slam/surfel_resolve_packed; slam/surfel_fuse
// reads the ids in place (INDEX_STRIDE 2).
//
// A second target of the same size at the same pose (p.second_footprint >= 0) takes the surfels
// of confidence >= p.second_min_conf as discs capped at p.second_footprint pixels, in the same
// pass: one read and one transform of each surfel serve the model maps for tracking and the
// label view of the semantic stage (DenseSlam, SlamConfig::label_view_footprint_px).
#include "common/surfel_footprint.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 1) readonly buffer Counters { uint counters[]; };
layout(std430, binding = 2) buffer PackedA { uint64_t packed_a[]; };
layout(std430, binding = 3) buffer PackedB { uint64_t packed_b[]; };
layout(push_constant) uniform Push { SurfelRenderParams p; };

// The footprint's pixels of a width-wide target take the minimum with key.
#define SPLAT_INTO(target, f, key)                                                \
  for (int dy = -f.reach; dy <= f.reach; ++dy)                                    \
    for (int dx = -f.reach; dx <= f.reach; ++dx) {                                \
      if (!splat_covers(f, dx, dy, p.width, p.height)) continue;                  \
      atomicMin(target[uint(f.centre.y + dy) * p.width + uint(f.centre.x + dx)], key); \
    }

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= min(counters[p.count_slot], p.capacity)) return;
  const Surfel s = surfels[id];
  const SplatFootprint f = splat_footprint(s, p);
  if (f.drawn) {
    const uint64_t key = (uint64_t(floatBitsToUint(f.pc.z)) << 32) | uint64_t(id);
    SPLAT_INTO(packed_a, f, key)
  }
  if (p.second_footprint >= 0.0f) {
    SurfelRenderParams q = p;
    q.min_conf = p.second_min_conf;
    q.max_footprint = p.second_footprint;
    const SplatFootprint g = splat_footprint(s, q);
    if (g.drawn) {
      const uint64_t key = (uint64_t(floatBitsToUint(g.pc.z)) << 32) | uint64_t(id);
      SPLAT_INTO(packed_b, g, key)
    }
  }
}

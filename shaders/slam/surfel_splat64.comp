#version 450
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
// slam/surfel_splat in one pass, on devices with 64-bit buffer atomics: every pixel a surfel
// covers takes the atomic minimum of (depth bits << 32 | surfel id), so the closest surfel wins
// and the lowest id among equal depths, the same winner as the two passes of slam/surfel_splat
// (positive floats order as their bit patterns). Empty pixels keep all ones. The packed words
// are split into a target's depth and index by slam/surfel_resolve_packed.
//
// A second target of the same size at the same pose (p.second_footprint >= 0) takes the surfels
// of confidence >= p.second_min_conf as discs capped at p.second_footprint pixels, in the same
// pass: one read and one transform of each surfel serve the model maps for tracking and the
// label view of the semantic stage (DenseSlam, SlamConfig::label_view_footprint_px).
//
// The _texels variants read the surfels' rows through a uniform texel buffer (common/texel_reads.glsl).
#include "common/surfel_footprint.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0) in;
INPUT_VEC4(0, Rows, rows);  // four vec4 rows per surfel
layout(std430, binding = 1) readonly buffer Counters { uint counters[]; };
layout(std430, binding = 2) buffer PackedA { uint64_t packed_a[]; };
layout(std430, binding = 3) buffer PackedB { uint64_t packed_b[]; };
layout(push_constant) uniform Push { SurfelRenderParams p; };

// The footprint's pixels of a width-wide target take the minimum with key.
#define SPLAT_INTO(target, f, key)                                                       \
  for (int dy = -f.reach; dy <= f.reach; ++dy)                                           \
    for (int dx = -f.reach; dx <= f.reach; ++dx) {                                       \
      if (!splat_covers(f, dx, dy, p.width, p.height)) continue;                         \
      const uint x = uint(f.centre.x + dx), y = uint(f.centre.y + dy);                   \
      atomicMin(target[y * p.width + x], key);                                           \
    }

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= min(counters[p.count_slot], p.capacity)) return;
  const Surfel s = surfel_rows(LOAD4(rows, id * 4u), LOAD4(rows, id * 4u + 1u), vec4(0.0f));  // position, normal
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

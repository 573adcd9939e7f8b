#version 450
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
// Removes stale unstable surfels (common/surfel.glsl surfel_keep) by compaction into the other
// buffer of the ping-pong pair: kept surfels take slots from the destination's atomic counter
// (which the host zeroed; one atomic add per subgroup for its kept surfels), removed ones are
// counted (one add per subgroup). remap[id] records where source surfel id
// went (NONE if removed, and for every id the dispatch covers past the live count), so data
// kept per surfel elsewhere (the per-surfel semantic baseline) can follow the compaction.
#include "common/slam_params.glsl"
#include "common/surfel.glsl"
#include "common/texel_reads.glsl"

#define REMOVED 3u
#define NONE 0xFFFFFFFFu

layout(local_size_x_id = 0) in;
// The surfels as four rows of words each (slam/surfel_cleanup_texels: through a texel view), so
// a kept surfel is copied bit for bit.
INPUT_UVEC4(0, Source, src);
layout(std430, binding = 1) writeonly buffer Destination { uvec4 dst[]; };
layout(std430, binding = 2) buffer Counters { uint counters[]; };
layout(std430, binding = 3) writeonly buffer Remap { uint remap[]; };
layout(push_constant) uniform Push { SurfelCleanupParams p; };

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= min(p.dispatched, p.capacity)) return;
  if (id >= min(counters[p.src_slot], p.capacity)) {
    remap[id] = NONE;
    return;
  }
  const uvec4 r0 = LOAD4(src, id * 4u), r1 = LOAD4(src, id * 4u + 1u), r2 = LOAD4(src, id * 4u + 2u),
              r3 = LOAD4(src, id * 4u + 3u);
  const Surfel s = Surfel(uintBitsToFloat(r0), uintBitsToFloat(r1), uintBitsToFloat(r2), r3);
  const uint keep = surfel_keep(s, float(p.frame), p.stable_conf, float(p.max_unseen)) ? 1u : 0u;
  // The subgroup's kept surfels take consecutive slots with one atomic add (the elected lane's;
  // subgroupMax hands its result to the others, which hold 0).
  const uint rank = subgroupExclusiveAdd(keep), kept = subgroupAdd(keep), removed = subgroupAdd(1u - keep);
  uint base = 0u;
  if (subgroupElect()) {
    if (kept > 0u) base = atomicAdd(counters[p.dst_slot], kept);
    if (removed > 0u) atomicAdd(counters[REMOVED], removed);
  }
  base = subgroupMax(base);
  if (keep == 1u) {
    const uint slot = base + rank;
    dst[slot * 4u] = r0;
    dst[slot * 4u + 1u] = r1;
    dst[slot * 4u + 2u] = r2;
    dst[slot * 4u + 3u] = r3;
    remap[id] = slot;
  } else {
    remap[id] = NONE;
  }
}

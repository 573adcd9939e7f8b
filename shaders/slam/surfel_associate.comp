#version 450
// The surfel fusion's association (DESIGN.md "Surfel fusion"), from the map's side: each surfel in
// view offers itself to the (up to 3×3) frame pixels whose window holds the index pixel it lands
// on (common/surfel_fuse.glsl), and each pixel keeps the compatible surfel nearest its viewing
// ray, the lower grid pixel on ties (below). slam/surfel_fuse then claims and merges.
//
// Why from the surfels: searched from the pixels, every pixel walked a 10×10 window of a 4×
// index map for the few index pixels holding a surfel, loads scattered over 9.8 MB that missed
// the cache. From the surfels, the rows are read in order and each surfel looks at 4–9
// neighbouring pixels of the frame's vertex and normal maps. The candidates are the surfels the
// index map held: a first pass (mode 2) takes each grid pixel's least depth, and only the surfels
// at that depth offer themselves (the index map kept the nearest in depth of the surfels landing
// on one grid pixel; offering the hidden ones too merged measurements into a layer behind and
// cost 0.09 cm of ATE on tum-fr1-rpy).
//
// A pixel keeps the least (distance, grid pixel) rather than (distance, id): the front surfel is
// the only one offering from its grid pixel, which it records in the grid's ids, and the tie on
// equal distances is then broken by where the surfels lie, not by their slots, which the
// atomic appends and compactions give in no defined order (with the ids, a rare exact tie made
// whole runs differ). With 64-bit buffer atomics (slam/surfel_associate64): after the depth pass
// one pass (mode 0), the minimum of (distance bits << 32 | grid pixel) per pixel (non-negative
// floats order as their bit patterns). Without: two, mode 0 the least distance, mode 1 the least
// grid pixel at exactly that distance (the same arithmetic each time, so depths and distances
// match bit for bit). slam/surfel_fuse reads the surfel's id from the grid's ids. Two surfels at
// exactly the same depth on one grid pixel both pass the depth test and both write its id: the
// pixels they offered to then merge into whichever wrote last (the index map took the lower id).
//
// The _texels variants read the surfels and the frame through uniform texel buffers.
#ifdef PACKED64
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_KHR_memory_scope_semantics : require
#endif
#include "common/texel_reads.glsl"
#include "common/surfel_fuse.glsl"

#define NONE 0xFFFFFFFFu
#define DEPTH_PASS 2u

layout(local_size_x_id = 0) in;
// Index pixels a window reaches beyond its pixel's block on each side (SurfelMapConfig::search_margin).
layout(constant_id = 3) const int SEARCH_MARGIN = 3;
INPUT_VEC4(0, Rows, rows);  // four vec4 rows per surfel
INPUT_VEC4(1, FrameVertices, frame_vertices);
INPUT_VEC4(2, FrameNormals, frame_normals);
layout(std430, binding = 3) readonly buffer Counters { uint counters[]; };
// The grid's least depth bits per grid pixel (the frame at index_scale times its resolution), all
// ones where nothing lands: written by the depth pass, read through binding 5 by the others.
layout(std430, binding = 4) buffer Front { uint front[]; };
INPUT_UINT(5, FrontIn, front_in);
// The id of the front surfel of each grid pixel that offered (others are not read: not filled).
layout(std430, binding = 6) writeonly buffer GridIds { uint grid_ids[]; };
#ifdef PACKED64
layout(std430, binding = 7) buffer Best { uint64_t best[]; };  // all ones: none
#else
layout(std430, binding = 7) buffer BestDistance { uint best_d2[]; };  // all ones: none
layout(std430, binding = 8) buffer BestGrid { uint best_g[]; };       // all ones: none
#endif
layout(push_constant) uniform Push { SurfelAssociateParams p; };

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= min(counters[p.count_slot], p.capacity)) return;
  const vec4 row0 = LOAD4(rows, id * 4u);
  const FuseLanding l = fuse_landing(surfel_rows(row0, LOAD4(rows, id * 4u + 1u), vec4(0.0f)), p);
  if (!l.drawn) return;
  const uint g = uint(l.q.y) * (p.width * p.index_scale) + uint(l.q.x);
  if (p.mode == DEPTH_PASS) {
    atomicMin(front[g], floatBitsToUint(l.pc.z));
    return;
  }
  if (LOAD1(front_in, g) != floatBitsToUint(l.pc.z)) return;  // hidden behind another on its grid pixel
  if (p.mode == 0u) grid_ids[g] = id;
  const FuseCandidates c = fuse_candidates(l.q, int(p.index_scale), SEARCH_MARGIN, p.width, p.height);
  for (int y = c.lo.y; y <= c.hi.y; ++y)
    for (int x = c.lo.x; x <= c.hi.x; ++x) {
      const uint i = uint(y) * p.width + uint(x);
      const float d2 = fuse_claim_distance2(l, LOAD4(frame_vertices, i), LOAD4(frame_normals, i),
                                            p.max_depth_diff, p.depth_diff_rel, p.min_normal_cos);
      if (d2 < 0.0f) continue;
#ifdef PACKED64
      const uint64_t key = (uint64_t(floatBitsToUint(d2)) << 32) | uint64_t(g);
      // Most offers lose to one already made: a relaxed atomic load skips their atomic minimum. The
      // words only decrease, so a loaded word at or below the key means the key cannot win.
      if (key < atomicLoad(best[i], gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed))
        atomicMin(best[i], key);
#else
      if (p.mode == 0u) {
        atomicMin(best_d2[i], floatBitsToUint(d2));
      } else if (best_d2[i] == floatBitsToUint(d2)) {
        atomicMin(best_g[i], g);
      }
#endif
    }
}

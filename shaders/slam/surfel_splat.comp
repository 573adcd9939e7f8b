#version 450
// Renders the surfel map at a pose into a depth and an index buffer (closest surfel wins), in
// two passes over the surfels: mode 0 takes the atomic minimum of each covered pixel's depth
// (positive floats order as their bit patterns), mode 1 writes the surfel's id where its depth
// won (the lowest id among equal depths). max_footprint = 0 splats one pixel; otherwise a disc of
// the surfel's projected radius, capped in pixels (pictures and the model maps for tracking).
#include "common/surfel_footprint.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 1) readonly buffer Counters { uint counters[]; };
layout(std430, binding = 2) buffer Depth { uint depth_rw[]; };
layout(std430, binding = 3) buffer Index { uint index_rw[]; };
layout(push_constant) uniform Push { SurfelRenderParams p; };

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= min(counters[p.count_slot], p.capacity)) return;
  const SplatFootprint f = splat_footprint(surfels[id], p);
  if (!f.drawn) return;
  const uint bits = floatBitsToUint(f.pc.z);
  for (int dy = -f.reach; dy <= f.reach; ++dy)
    for (int dx = -f.reach; dx <= f.reach; ++dx) {
      if (!splat_covers(f, dx, dy, p.width, p.height)) continue;
      const uint j = uint(f.centre.y + dy) * p.width + uint(f.centre.x + dx);
      if (p.mode == 0u) {
        atomicMin(depth_rw[j], bits);
      } else if (depth_rw[j] == bits) {
        atomicMin(index_rw[j], id);
      }
    }
}

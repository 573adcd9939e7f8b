#version 450
// Blended model maps, after slam/surfel_splat's depth pass: adds each drawn surfel's share to
// every pixel it covers whose closest depth it lies within the blend window of (the window,
// the shares and why: common/surfel_blend.glsl). The pixels covered are slam/surfel_splat's
// (common/surfel_footprint.glsl).
#include "common/surfel_blend.glsl"
#include "common/surfel_footprint.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 1) readonly buffer Counters { uint counters[]; };
layout(std430, binding = 2) readonly buffer Depth { uint depth_in[]; };
layout(std430, binding = 3) buffer Blend { int blend_rw[]; };
layout(push_constant) uniform Push { SurfelRenderParams p; };

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= min(counters[p.count_slot], p.capacity)) return;
  const Surfel s = surfels[id];
  const SplatFootprint f = splat_footprint(s, p);
  if (!f.drawn) return;
  const int w = blend_weight(s.pos_conf.w);
  for (int dy = -f.reach; dy <= f.reach; ++dy)
    for (int dx = -f.reach; dx <= f.reach; ++dx) {
      if (!splat_covers(f, dx, dy, p.width, p.height)) continue;
      const ivec2 q = f.centre + ivec2(dx, dy);
      const uint j = uint(q.y) * p.width + uint(q.x);
      const float z_min = uintBitsToFloat(depth_in[j]);  // this surfel drew here, so not empty
      if (!in_blend_window(f.pc.z, z_min, p.blend_rel)) continue;
      const ivec4 share =
          blend_share(ray_plane_depth(p.intrinsics, float(q.x), float(q.y), f.pc, f.nc, z_min, p.blend_rel), z_min, f.nc, w);
      const uint b = j * blend_stride;
      atomicAdd(blend_rw[b], share.x);
      atomicAdd(blend_rw[b + 1u], share.y);
      atomicAdd(blend_rw[b + 2u], share.z);
      atomicAdd(blend_rw[b + 3u], share.w);
      atomicAdd(blend_rw[b + 4u], w);
    }
}

#version 450
// Blended model maps, after slam/surfel_splat's depth pass: adds each drawn surfel's share to
// every pixel it covers whose closest depth it lies within the blend window of (the window,
// the shares and why: common/surfel_blend.glsl). The pixels covered are slam/surfel_splat's.
#include "common/camera.glsl"
#include "common/slam_params.glsl"
#include "common/surfel.glsl"
#include "common/surfel_blend.glsl"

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
  if (s.pos_conf.w < p.min_conf) return;
  const vec3 pc = vec3(p.world_to_camera * vec4(s.pos_conf.xyz, 1.0f));
  if (pc.z < p.near_m || pc.z > p.far_m) return;
  const vec3 nc = mat3(p.world_to_camera) * s.normal_radius.xyz;
  if (dot(nc, pc) > 0.0f) return;
  const vec2 uv = project(p.intrinsics, pc);
  const ivec2 c = ivec2(floor(uv + 0.5f));
  const float r_px = min(p.max_footprint, s.normal_radius.w * p.intrinsics.x / pc.z);
  const int reach = p.max_footprint > 0.0f ? int(ceil(r_px)) : 0;
  const int w = blend_weight(s.pos_conf.w);
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const ivec2 q = c + ivec2(dx, dy);
      if (q.x < 0 || q.y < 0 || q.x >= int(p.width) || q.y >= int(p.height)) continue;
      if (reach > 0 && float(dx * dx + dy * dy) > r_px * r_px + 0.25f) continue;
      const uint j = uint(q.y) * p.width + uint(q.x);
      const float z_min = uintBitsToFloat(depth_in[j]);  // this surfel drew here, so not empty
      if (!in_blend_window(pc.z, z_min, p.blend_rel)) continue;
      const ivec4 share =
          blend_share(ray_plane_depth(p.intrinsics, float(q.x), float(q.y), pc, nc, z_min, p.blend_rel), z_min, nc, w);
      const uint b = j * blend_stride;
      atomicAdd(blend_rw[b], share.x);
      atomicAdd(blend_rw[b + 1u], share.y);
      atomicAdd(blend_rw[b + 2u], share.z);
      atomicAdd(blend_rw[b + 3u], share.w);
      atomicAdd(blend_rw[b + 4u], w);
    }
}

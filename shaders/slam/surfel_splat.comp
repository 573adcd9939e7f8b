#version 450
// Renders the surfel map at a pose into a depth and an index buffer (closest surfel wins), in
// two passes over the surfels: mode 0 takes the atomic minimum of each covered pixel's depth
// (positive floats order as their bit patterns), mode 1 writes the surfel's id where its depth
// won (the lowest id among equal depths). max_footprint = 0 splats one pixel (the 4× index map
// of fusion); otherwise a disc of the surfel's projected radius, capped in pixels (pictures and
// the model maps for tracking).
#include "common/camera.glsl"
#include "common/slam_params.glsl"
#include "common/surfel.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 1) readonly buffer Counters { uint counters[]; };
layout(std430, binding = 2) buffer Depth { uint depth_rw[]; };
layout(std430, binding = 3) buffer Index { uint index_rw[]; };
layout(push_constant) uniform Push { SurfelRenderParams p; };

void main() {
  const uint id = gl_GlobalInvocationID.x;
  if (id >= min(counters[p.count_slot], p.capacity)) return;
  const Surfel s = surfels[id];
  if (s.pos_conf.w < p.min_conf) return;
  const vec3 pc = vec3(p.world_to_camera * vec4(s.pos_conf.xyz, 1.0f));
  if (pc.z < p.near_m || pc.z > p.far_m) return;
  const vec3 nc = mat3(p.world_to_camera) * s.normal_radius.xyz;
  if (dot(nc, pc) > 0.0f) return;  // back face: the surfel was seen from its other side
  const vec2 uv = project(p.intrinsics, pc);
  const ivec2 c = ivec2(floor(uv + 0.5f));
  const float r_px = min(p.max_footprint, s.normal_radius.w * p.intrinsics.x / pc.z);
  const int reach = p.max_footprint > 0.0f ? int(ceil(r_px)) : 0;
  const uint bits = floatBitsToUint(pc.z);
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const ivec2 q = c + ivec2(dx, dy);
      if (q.x < 0 || q.y < 0 || q.x >= int(p.width) || q.y >= int(p.height)) continue;
      if (reach > 0 && float(dx * dx + dy * dy) > r_px * r_px + 0.25f) continue;
      const uint j = uint(q.y) * p.width + uint(q.x);
      if (p.mode == 0u) {
        atomicMin(depth_rw[j], bits);
      } else if (depth_rw[j] == bits) {
        atomicMin(index_rw[j], id);
      }
    }
}

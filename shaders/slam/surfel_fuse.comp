#version 450
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
// Surfel fusion of one frame (DESIGN.md "Surfel fusion"), two passes over the frame's pixels after
// slam/surfel_associate has given each pixel its surfel. Mode 0: the pixel claims its surfel
// (atomic min of the pixel id, so each surfel takes exactly one measurement per frame; the host
// resets the claims of the live surfels before this pass). Mode 1: the claim's winner merges
// (common/surfel.glsl surfel_merge: the position, normal and colour rows; the label row stays);
// the valid pixels without a surfel append one, each subgroup taking its slots from the atomic
// counter at once, refused and counted once the capacity is full.
#include "common/texel_reads.glsl"
#include "common/filter.glsl"
#include "common/slam_params.glsl"
#include "common/surfel.glsl"
#include "common/surfel_fuse.glsl"

#define NONE 0xFFFFFFFFu
#define REFUSED 2u

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// Words per pixel of the association: 2 (slam/surfel_associate64's packed words: the grid pixel,
// then the distance bits, as a little-endian 64-bit word) or 1 (the grid pixels of its two-pass form).
layout(constant_id = 3) const uint INDEX_STRIDE = 1;
// The read-only inputs: through uniform texel buffers in slam/surfel_fuse_texels (on llvmpipe a
// texel fetch gathers, a storage-buffer load loops over the SIMD lanes), through storage buffers
// here, the variant for devices whose texel views cannot span them (gpu::texels_fit).
INPUT_VEC4(0, FrameVertices, frame_vertices);
INPUT_VEC4(1, FrameNormals, frame_normals);
INPUT_UINT(2, FrameColor, frame_color);
INPUT_UINT(3, Association, association);  // slam/surfel_associate: its surfel's grid pixel, NONE if none
INPUT_UINT(9, GridIds, grid_ids);         // ... and the id of the surfel there
INPUT_VEC4(7, SurfelRows, surfel_rows_in);  // binding 4's surfels, four vec4 rows each
INPUT_UINT(8, ClaimsIn, claims_in);         // mode 1 reads what mode 0 wrote into binding 6
layout(std430, binding = 4) buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 5) buffer Counters { uint counters[]; };
layout(std430, binding = 6) buffer Claims { uint claims[]; };
layout(push_constant) uniform Push { SurfelFuseParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const uint g = LOAD1(association, i * INDEX_STRIDE);
  if (p.mode == 0u) {
    const uint best = g == NONE ? NONE : LOAD1(grid_ids, g);
    if (best != NONE) atomicMin(claims[best], i);
    return;
  }
  const vec4 v = LOAD4(frame_vertices, i);
  const vec4 n = LOAD4(frame_normals, i);
  const FusePixel f = fuse_pixel(v, n, p);
  if (!f.valid) return;
  const uint best = g == NONE ? NONE : LOAD1(grid_ids, g);
  const vec3 rgb = fuse_rgb(LOAD1(frame_color, i));
  const float alpha = surfel_alpha(float(xy.x), float(xy.y), float(p.width), float(p.height), p.sigma);
  const float radius = surfel_radius(v.z, p.intrinsics.x, n.z);
  if (best != NONE) {
    if (LOAD1(claims_in, best) != i) return;  // another pixel of this frame updates that surfel
    const Surfel s = surfel_rows(LOAD4(surfel_rows_in, best * 4u), LOAD4(surfel_rows_in, best * 4u + 1u),
                                 LOAD4(surfel_rows_in, best * 4u + 2u));
    const Surfel o = surfel_merge(s, f.p, f.n, rgb, radius, alpha, p.frame, p.coarsen_ratio);
    surfels[best].pos_conf = o.pos_conf;
    surfels[best].normal_radius = o.normal_radius;
    surfels[best].color_time = o.color_time;
    return;
  }
  // The appending pixels of this subgroup take consecutive slots with one atomic add (the
  // elected lane's; subgroupMax hands its result to the others, which hold 0).
  const uint rank = subgroupExclusiveAdd(1u), appending = subgroupAdd(1u);
  uint base = 0u;
  if (subgroupElect()) base = atomicAdd(counters[p.count_slot], appending);
  base = subgroupMax(base);
  const uint slot = base + rank;
  // Past the capacity: undone and counted, so the count stays at the capacity.
  const uint refused = subgroupAdd(slot >= p.capacity ? 1u : 0u);
  if (refused > 0u && subgroupElect()) {
    atomicAdd(counters[p.count_slot], 0u - refused);
    atomicAdd(counters[REFUSED], refused);
  }
  if (slot < p.capacity) surfels[slot] = surfel_new(f.p, f.n, rgb, radius, alpha, p.frame);
}

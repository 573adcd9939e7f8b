#version 450
// The rendered index buffer -> model maps in the rendering camera's frame: vertex and normal
// (w = 1 where a surfel was drawn), colour (rgb, w = confidence) and intensity (-1 where empty,
// so slam/intensity_gradient leaves holes out). With blend_rel > 0 the vertex and normal are the
// blended ones (common/surfel_blend.glsl; colour and intensity stay the closest surfel's).
//
// Built a second time with PACKED (slam/surfel_resolve_packed): the input is
// slam/surfel_splat64's packed words, which this pass also splits into the target's index and
// depth buffers; with p.mode 1 it does only that (the second target of a splat, which has no
// model maps). No blending there (the host uses the two-pass splat for blended maps).
#include "common/filter.glsl"
#include "common/slam_params.glsl"
#include "common/surfel.glsl"
#include "common/surfel_blend.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// slam/surfel_resolve_packed_texels reads the surfels' rows and the packed words through
// uniform texel buffers (common/texel_reads.glsl).
INPUT_VEC4(0, Rows, rows);  // four vec4 rows per surfel
#ifdef PACKED
INPUT_UVEC2(1, Packed, packed_in);  // (id, depth bits): little-endian 64-bit words
#else
layout(std430, binding = 1) readonly buffer Index { uint index_in[]; };
#endif
layout(std430, binding = 2) writeonly buffer VertexOut { vec4 vertex_out[]; };
layout(std430, binding = 3) writeonly buffer NormalOut { vec4 normal_out[]; };
layout(std430, binding = 4) writeonly buffer ColorOut { vec4 color_out[]; };
layout(std430, binding = 5) writeonly buffer IntensityOut { float intensity_out[]; };
#ifdef PACKED
layout(std430, binding = 6) writeonly buffer IndexOut { uint index_out[]; };
layout(std430, binding = 7) writeonly buffer DepthOut { uint depth_out[]; };
#else
layout(std430, binding = 6) readonly buffer Depth { uint depth_in[]; };
layout(std430, binding = 7) readonly buffer Blend { int blend_in[]; };
#endif
layout(push_constant) uniform Push { SurfelRenderParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint j = xy.y * p.width + xy.x;
#ifdef PACKED
  const uvec2 word = LOAD2(packed_in, j);
  const uint id = word.x;
  index_out[j] = id;
  depth_out[j] = word.y;
  if (p.mode == 1u) return;
#else
  const uint id = index_in[j];
#endif
  if (id == 0xFFFFFFFFu) {
    vertex_out[j] = vec4(0.0f);
    normal_out[j] = vec4(0.0f);
    color_out[j] = vec4(0.0f);
    intensity_out[j] = -1.0f;
    return;
  }
  const Surfel s = surfel_rows(LOAD4(rows, id * 4u), LOAD4(rows, id * 4u + 1u), LOAD4(rows, id * 4u + 2u));
#ifndef PACKED
  if (p.blend_rel > 0.0f) {
    const uint b = j * blend_stride;
    const float z_min = uintBitsToFloat(depth_in[j]);
    vertex_out[j] = vec4(blended_vertex(p.intrinsics, float(xy.x), float(xy.y), z_min, blend_in[b], blend_in[b + 4u]), 1.0f);
    normal_out[j] = vec4(blended_normal(ivec3(blend_in[b + 1u], blend_in[b + 2u], blend_in[b + 3u])), 1.0f);
  } else
#endif
  {
    vertex_out[j] = vec4(vec3(p.world_to_camera * vec4(s.pos_conf.xyz, 1.0f)), 1.0f);
    normal_out[j] = vec4(mat3(p.world_to_camera) * s.normal_radius.xyz, 1.0f);
  }
  color_out[j] = vec4(s.color_time.rgb, s.pos_conf.w);
  const vec3 c = s.color_time.rgb;
  intensity_out[j] = 0.299f * c.r + 0.587f * c.g + 0.114f * c.b;
}

#version 450
// One 2× pyramid level of a camera-space vertex map (common/pyramid.glsl pyramid_vertex).
#include "common/preprocess_params.glsl"
#include "common/pyramid.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_VEC4(0, VertexIn, vertex_in);  // a texel buffer in slam/vertex_pyramid_texels
layout(std430, binding = 1) writeonly buffer VertexOut { vec4 vertex_out[]; };
layout(push_constant) uniform Push { PyramidParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.out_width || xy.y >= p.out_height) return;
  const uint i = 2u * xy.y * p.in_width + 2u * xy.x;  // out sizes are floor(in / 2): i+1, i+W exist
  vertex_out[xy.y * p.out_width + xy.x] =
      pyramid_vertex(LOAD4(vertex_in, i), LOAD4(vertex_in, i + 1u), LOAD4(vertex_in, i + p.in_width),
                     LOAD4(vertex_in, i + p.in_width + 1u), p.max_diff);
}

#version 450
// Vertex map -> normal map by central differences (common/normal.glsl); border pixels invalid.
#include "common/normal.glsl"
#include "common/preprocess_params.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_VEC4(0, VertexIn, vertex_in);  // a texel buffer in slam/normal_map_texels
layout(std430, binding = 1) writeonly buffer NormalOut { vec4 normal_out[]; };
layout(push_constant) uniform Push { ImageParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  if (xy.x == 0u || xy.y == 0u || xy.x + 1u >= p.width || xy.y + 1u >= p.height) {
    normal_out[i] = vec4(0.0f);
    return;
  }
  normal_out[i] = normal_from_neighbours(LOAD4(vertex_in, i - 1u), LOAD4(vertex_in, i + 1u),
                                         LOAD4(vertex_in, i - p.width), LOAD4(vertex_in, i + p.width));
}

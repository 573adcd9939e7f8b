#version 450
// Vertex map -> normal map by central differences (common/normal.glsl); border pixels invalid.
#include "common/normal.glsl"
#include "common/preprocess_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer VertexIn { vec4 vertex_in[]; };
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
  normal_out[i] = normal_from_neighbours(vertex_in[i - 1u], vertex_in[i + 1u],
                                         vertex_in[i - p.width], vertex_in[i + p.width]);
}

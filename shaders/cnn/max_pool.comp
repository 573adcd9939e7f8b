#version 450
// Max pooling, kernel×kernel window with stride; padded positions never win (they are
// skipped, as ONNX MaxPool defines). One invocation per output element.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(std430, binding = 0) readonly buffer ActIn { float act_in[]; };
layout(std430, binding = 1) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { PoolParams p; };

void main() {
  const uvec3 g = gl_GlobalInvocationID;
  if (g.x >= p.out_w || g.y >= p.out_h || g.z >= p.c) return;
  const int y0 = int(g.y * p.stride) - int(p.pad);
  const int x0 = int(g.x * p.stride) - int(p.pad);
  const uint plane = g.z * p.in_h * p.in_w;
  float m = -3.402823466e38f;
  for (int dy = 0; dy < int(p.kernel); ++dy) {
    const int y = y0 + dy;
    if (y < 0 || y >= int(p.in_h)) continue;
    for (int dx = 0; dx < int(p.kernel); ++dx) {
      const int x = x0 + dx;
      if (x < 0 || x >= int(p.in_w)) continue;
      m = max(m, act_in[plane + uint(y) * p.in_w + uint(x)]);
    }
  }
  act_out[(g.z * p.out_h + g.y) * p.out_w + g.x] = m;
}

#version 450
// Edge-preserving bilateral filter of metric depth (common/filter.glsl bilateral_weight);
// invalid pixels stay invalid.
#include "common/filter.glsl"
#include "common/slam_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer DepthIn { float depth_in[]; };
layout(std430, binding = 1) writeonly buffer DepthOut { float depth_out[]; };
layout(push_constant) uniform Push { BilateralParams p; };

void main() {
  const ivec2 xy = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = ivec2(p.width, p.height);
  if (xy.x >= size.x || xy.y >= size.y) return;
  const float dc = depth_in[xy.y * size.x + xy.x];
  if (dc <= 0.0f) {
    depth_out[xy.y * size.x + xy.x] = 0.0f;
    return;
  }
  float sum = 0.0f;
  float wsum = 0.0f;
  for (int dy = -p.radius; dy <= p.radius; ++dy) {
    const int y = xy.y + dy;
    if (y < 0 || y >= size.y) continue;
    for (int dx = -p.radius; dx <= p.radius; ++dx) {
      const int x = xy.x + dx;
      if (x < 0 || x >= size.x) continue;
      const float dn = depth_in[y * size.x + x];
      const float w = bilateral_weight(dx, dy, dc, dn, p.inv_2ss, p.inv_2sd, p.max_diff);
      sum += w * dn;
      wsum += w;
    }
  }
  depth_out[xy.y * size.x + xy.x] = sum / wsum;  // wsum >= 1: the centre always counts
}

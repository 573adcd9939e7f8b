#version 450
// Edge-preserving bilateral filter of metric depth (common/filter.glsl bilateral_weight);
// invalid pixels stay invalid. Each invocation filters PX consecutive pixels of a row; at the
// default radius (R_FAST) their window rows are loaded once for all of them (40 loads for 4
// pixels instead of 100: on lavapipe a storage-buffer load is a loop over the SIMD lanes), with
// the taps summed in the same order as the per-pixel loop used for other radii. The host
// dispatches ceil(width / PX) columns.
#extension GL_EXT_control_flow_attributes : require
#include "common/filter.glsl"
#include "common/slam_params.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_FLOAT(0, DepthIn, depth_in);  // a texel buffer in slam/bilateral_texels
layout(std430, binding = 1) writeonly buffer DepthOut { float depth_out[]; };
layout(push_constant) uniform Push { BilateralParams p; };

const uint PX = 4u;    // pixels per invocation (engine/slam/bilateral.cpp divides by it)
const int R_FAST = 2;  // the radius whose window is loaded once per invocation

// One pixel with its own loads (radii other than R_FAST).
float filtered(ivec2 xy, ivec2 size, float dc) {
  float sum = 0.0f;
  float wsum = 0.0f;
  for (int dy = -p.radius; dy <= p.radius; ++dy) {
    const int y = xy.y + dy;
    if (y < 0 || y >= size.y) continue;
    for (int dx = -p.radius; dx <= p.radius; ++dx) {
      const int x = xy.x + dx;
      if (x < 0 || x >= size.x) continue;
      const float dn = LOAD1(depth_in, y * size.x + x);
      const float w = bilateral_weight(dx, dy, dc, dn, p.inv_2ss, p.inv_2sd, p.max_diff);
      sum += w * dn;
      wsum += w;
    }
  }
  return sum / wsum;  // wsum >= 1: the centre always counts
}

void main() {
  const ivec2 size = ivec2(p.width, p.height);
  const int x0 = int(gl_GlobalInvocationID.x * PX);
  const int y = int(gl_GlobalInvocationID.y);
  if (x0 >= size.x || y >= size.y) return;
  if (p.radius != R_FAST) {
    for (int k = 0; k < int(PX); ++k) {
      const ivec2 xy = ivec2(x0 + k, y);
      if (xy.x >= size.x) break;
      const float dc = LOAD1(depth_in, y * size.x + xy.x);
      depth_out[y * size.x + xy.x] = dc <= 0.0f ? 0.0f : filtered(xy, size, dc);
    }
    return;
  }
  // Rows y-R..y+R, columns x0-R..x0+PX-1+R, clamped into the image (taps outside are skipped).
  const int span = int(PX) + 2 * R_FAST;
  float win[2 * R_FAST + 1][PX + 2u * uint(R_FAST)];
  [[unroll]] for (int r = 0; r <= 2 * R_FAST; ++r) {
    const int row = clamp(y + r - R_FAST, 0, size.y - 1) * size.x;
    [[unroll]] for (int c = 0; c < span; ++c) win[r][c] = LOAD1(depth_in, row + clamp(x0 + c - R_FAST, 0, size.x - 1));
  }
  [[unroll]] for (int k = 0; k < int(PX); ++k) {
    const int x = x0 + k;
    if (x >= size.x) break;
    const float dc = win[R_FAST][k + R_FAST];
    if (dc <= 0.0f) {
      depth_out[y * size.x + x] = 0.0f;
      continue;
    }
    float sum = 0.0f;
    float wsum = 0.0f;
    [[unroll]] for (int dy = -R_FAST; dy <= R_FAST; ++dy) {
      if (y + dy < 0 || y + dy >= size.y) continue;
      [[unroll]] for (int dx = -R_FAST; dx <= R_FAST; ++dx) {
        if (x + dx < 0 || x + dx >= size.x) continue;
        const float dn = win[dy + R_FAST][k + R_FAST + dx];
        const float w = bilateral_weight(dx, dy, dc, dn, p.inv_2ss, p.inv_2sd, p.max_diff);
        sum += w * dn;
        wsum += w;
      }
    }
    depth_out[y * size.x + x] = sum / wsum;
  }
}

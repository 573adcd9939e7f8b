#version 450
// The k×k convolution of cnn/conv2d for devices whose storage-buffer loads are the
// bottleneck (lavapipe: every SSBO load is a loop over the 8 SIMD lanes). Each lane loads a
// different weight (one load serves SG output channels), and subgroupBroadcast hands every
// lane each of those weights from registers; each lane computes PX consecutive output pixels
// for all OCB = SG·OCG channels of its workgroup's channel block. So per input channel and
// kernel tap, SG·OCG·PX multiply-adds cost OCG weight loads, and the input row is loaded
// once for K taps. No lane leaves early: every lane takes part in the broadcasts, and lanes
// past the image only skip their stores. Weights are packed by the host as
// [oc_block][ic][ky][kx][OCB] floats; bias, residual add and ReLU as in cnn/conv2d.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint K = 3;
layout(constant_id = 4) const uint STRIDE = 1;
layout(constant_id = 5) const uint PX = 4;
layout(constant_id = 6) const uint OCG = 2;
layout(constant_id = 7) const uint RELU = 0;
layout(constant_id = 8) const uint RESIDUAL = 0;
layout(constant_id = 9) const uint SG = 8;  // the device's subgroup size (the host checks)

layout(std430, binding = 0) readonly buffer ActIn { float act_in[]; };
layout(std430, binding = 1) readonly buffer Weights { float weights[]; };
layout(std430, binding = 2) readonly buffer Bias { float bias[]; };
layout(std430, binding = 3) readonly buffer Residual { float residual[]; };
layout(std430, binding = 4) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvParams p; };

const uint OCB = SG * OCG;
const uint SPAN = (PX - 1u) * STRIDE + K;

void main() {
  const uint lane = gl_SubgroupInvocationID;
  const uint blocks_per_row = (p.out_w + PX - 1u) / PX;
  const uint block = gl_GlobalInvocationID.x;
  const uint oy = min(block / blocks_per_row, p.out_h - 1u);
  const bool live = block < blocks_per_row * p.out_h;
  const uint ox0 = live ? (block - oy * blocks_per_row) * PX : 0u;
  const uint ob = gl_WorkGroupID.y;

  float acc[PX][OCB];
  for (uint g = 0u; g < OCG; ++g) {
    const float b = bias[ob * OCB + g * SG + lane];
    for (uint j = 0u; j < SG; ++j) {
      const float bj = subgroupBroadcast(b, j);
      for (uint x = 0u; x < PX; ++x) acc[x][g * SG + j] = bj;
    }
  }

  const int ix0 = int(ox0 * STRIDE) - int(p.pad);
  const int iy0 = int(oy * STRIDE) - int(p.pad);
  const int last_x = int(p.in_w) - 1, last_y = int(p.in_h) - 1;
  for (uint ic = 0u; ic < p.in_c; ++ic) {
    const uint plane = ic * p.in_h * p.in_w;
    for (uint ky = 0u; ky < K; ++ky) {
      const int iy = iy0 + int(ky);
      const bool row_in = iy >= 0 && iy <= last_y;
      const uint row_base = plane + uint(clamp(iy, 0, last_y)) * p.in_w;
      float row[SPAN];
      for (uint s = 0u; s < SPAN; ++s) {
        const int ix = ix0 + int(s);
        const float v = act_in[row_base + uint(clamp(ix, 0, last_x))];
        row[s] = (row_in && ix >= 0 && ix <= last_x) ? v : 0.0f;
      }
      const uint tap_base = ((ob * p.in_c + ic) * K + ky) * K * OCB;
      for (uint kx = 0u; kx < K; ++kx)
        for (uint g = 0u; g < OCG; ++g) {
          const float w = weights[tap_base + kx * OCB + g * SG + lane];
          for (uint j = 0u; j < SG; ++j) {
            const float wj = subgroupBroadcast(w, j);
            for (uint x = 0u; x < PX; ++x) acc[x][g * SG + j] += row[x * STRIDE + kx] * wj;
          }
        }
    }
  }

  if (!live) return;
  const uint plane_out = p.out_h * p.out_w;
  for (uint x = 0u; x < PX; ++x) {
    const uint ox = ox0 + x;
    if (ox >= p.out_w) break;
    for (uint o = 0u; o < OCB; ++o) {
      const uint oc = ob * OCB + o;
      if (oc >= p.out_c) break;
      const uint i = oc * plane_out + oy * p.out_w + ox;
      float v = acc[x][o];
      if (RESIDUAL != 0u) v += residual[i];
      if (RELU != 0u) v = max(v, 0.0f);
      act_out[i] = v;
    }
  }
}

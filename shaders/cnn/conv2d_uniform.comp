#version 450
// cnn/conv2d with the weights of one output-channel block in a uniform buffer, one dispatch
// per block (the host binds each block's range; it must fit maxUniformBufferRange). On
// lavapipe a uniform-buffer load is one vector gather while a storage-buffer load is a loop
// over the SIMD lanes, and weight loads are most of this kernel's loads. Otherwise as below.
//
// Direct k×k convolution with stride and zero padding, batch norm already folded into the
// weights, bias, optional residual add and ReLU fused (in that order, as ResNet's
// conv-bn-add-relu). Register blocking: each invocation computes PX consecutive output pixels
// of one row for 4·OCV output channels, so every input value loaded feeds 4·OCV
// multiply-adds and every weight vec4 feeds PX. Weights are packed by the host as
// [oc_block][ic][ky][kx][OCV] vec4s, so the inner loop reads contiguous vec4s that are the
// same for the whole workgroup (gl_GlobalInvocationID.y is uniform). K, STRIDE, PX and OCV are
// specialization constants, so every loop below has constant bounds and unrolls.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint K = 3;
layout(constant_id = 4) const uint STRIDE = 1;
layout(constant_id = 5) const uint PX = 4;
layout(constant_id = 6) const uint OCV = 2;
layout(constant_id = 7) const uint RELU = 0;
layout(constant_id = 8) const uint RESIDUAL = 0;

layout(std430, binding = 0) readonly buffer ActIn { float act_in[]; };
layout(constant_id = 9) const uint WEIGHT_VECS = 4096;  // vec4s of one block's weights (<= 64 KiB)
layout(std140, binding = 1) uniform Weights { vec4 weights[WEIGHT_VECS]; };
layout(std430, binding = 2) readonly buffer Bias { vec4 bias[]; };
layout(std430, binding = 3) readonly buffer Residual { float residual[]; };
layout(std430, binding = 4) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvBlockParams q; };
#define p q.conv

const uint SPAN = (PX - 1u) * STRIDE + K;  // input columns one output row block touches

void main() {
  // x: pixel blocks of the whole output plane, row-major, so lanes are not wasted at row
  // ends; y: output channel blocks (uniform across a workgroup).
  const uint blocks_per_row = (p.out_w + PX - 1u) / PX;
  const uint block = gl_GlobalInvocationID.x;
  const uint oy = block / blocks_per_row;
  const uint ox0 = (block - oy * blocks_per_row) * PX;
  const uint ob = q.block;
  if (oy >= p.out_h) return;

  vec4 acc[PX][OCV];
  for (uint j = 0u; j < OCV; ++j) {
    const vec4 b = bias[ob * OCV + j];
    for (uint x = 0u; x < PX; ++x) acc[x][j] = b;
  }

  const int ix0 = int(ox0 * STRIDE) - int(p.pad);
  const int iy0 = int(oy * STRIDE) - int(p.pad);
  const int last_x = int(p.in_w) - 1;
  uint wi = 0u;
  for (uint ic = 0u; ic < p.in_c; ++ic) {
    const uint plane = ic * p.in_h * p.in_w;
    for (uint ky = 0u; ky < K; ++ky, wi += K * OCV) {
      const int iy = iy0 + int(ky);
      if (iy < 0 || iy >= int(p.in_h)) continue;
      const uint row_base = plane + uint(iy) * p.in_w;
      float row[SPAN];
      for (uint s = 0u; s < SPAN; ++s) {
        const int ix = ix0 + int(s);
        const float v = act_in[row_base + uint(clamp(ix, 0, last_x))];
        row[s] = (ix >= 0 && ix <= last_x) ? v : 0.0f;
      }
      for (uint kx = 0u; kx < K; ++kx)
        for (uint j = 0u; j < OCV; ++j) {
          const vec4 w = weights[wi + kx * OCV + j];
          for (uint x = 0u; x < PX; ++x) acc[x][j] += row[x * STRIDE + kx] * w;
        }
    }
  }

  const uint plane_out = p.out_h * p.out_w;
  for (uint x = 0u; x < PX; ++x) {
    const uint ox = ox0 + x;
    if (ox >= p.out_w) break;
    for (uint j = 0u; j < OCV; ++j)
      for (uint c = 0u; c < 4u; ++c) {
        const uint oc = (ob * OCV + j) * 4u + c;
        if (oc >= p.out_c) break;
        const uint o = oc * plane_out + oy * p.out_w + ox;
        float v = acc[x][j][c];
        if (RESIDUAL != 0u) v += residual[o];
        if (RELU != 0u) v = max(v, 0.0f);
        act_out[o] = v;
      }
  }
}

#version 450
// Winograd F(M×M, 3×3), step 3 of 3 (see common/winograd.glsl): the output transform fused with
// the layer's bias, residual add and ReLU (in that order, as cnn/conv2d). One invocation per
// (tile, output channel): reads the tile's T² products M[ξ][o][t], computes the M×M outputs
// Aᵀ m A and writes those inside the output (tiles at the right and bottom edges may overhang).
#include "common/winograd.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint M = 2;
layout(constant_id = 4) const uint RELU = 0;
layout(constant_id = 5) const uint RESIDUAL = 0;
const uint T = M + 2u;

// The products and the residual: storage buffers, or texel buffers (R32F views) in
// cnn/winograd_output_texels, which llvmpipe gathers (see cnn/act_in.glsl).
#ifdef TEXELS
layout(binding = 0) uniform samplerBuffer products_texels;
float product(uint i) { return texelFetch(products_texels, int(i)).x; }
#else
layout(std430, binding = 0) readonly buffer Products { float products[]; };
float product(uint i) { return products[i]; }
#endif
layout(std430, binding = 1) readonly buffer Bias { float bias[]; };
#ifdef TEXELS
layout(binding = 2) uniform samplerBuffer residual_texels;
float residual_at(uint i) { return texelFetch(residual_texels, int(i)).x; }
#else
layout(std430, binding = 2) readonly buffer Residual { float residual[]; };
float residual_at(uint i) { return residual[i]; }
#endif
layout(std430, binding = 3) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { WinogradParams p; };

void main() {
  // (output channel, tile) numbered in one range, tiles fastest (as cnn/winograd_input).
  const uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  const uint o = i / p.tiles;
  const uint t = i - o * p.tiles;
  if (o >= p.out_c) return;
  const uint position_stride = p.out_cp * p.tiles_pad;
  const uint base = o * p.tiles_pad + t;
  float m[T][T];
  for (uint i = 0u; i < T; ++i)
    for (uint j = 0u; j < T; ++j) m[i][j] = product(base + (i * T + j) * position_stride);
  // e = Aᵀ m (M×T), then y = e A (y[i][j] = Σ_k e[i][k] Aᵀ[j][k]); the order of winograd_conv_cpu.
  float e[M][T];
  for (uint i = 0u; i < M; ++i)
    for (uint j = 0u; j < T; ++j) {
      float s = 0.0f;
      for (uint k = 0u; k < T; ++k) s += winograd_at(M, i, k) * m[k][j];
      e[i][j] = s;
    }
  const uint ty = t / p.tiles_x;
  const uint tx = t - ty * p.tiles_x;
  const float b = bias[o];
  const uint plane = o * p.out_h * p.out_w;
  for (uint i = 0u; i < M; ++i) {
    const uint oy = ty * M + i;
    if (oy >= p.out_h) break;
    for (uint j = 0u; j < M; ++j) {
      const uint ox = tx * M + j;
      if (ox >= p.out_w) break;
      float s = 0.0f;
      for (uint k = 0u; k < T; ++k) s += e[i][k] * winograd_at(M, j, k);
      float v = s + b;
      const uint idx = plane + oy * p.out_w + ox;
      if (RESIDUAL != 0u) v += residual_at(idx);
      if (RELU != 0u) v = max(v, 0.0f);
      act_out[idx] = v;
    }
  }
}

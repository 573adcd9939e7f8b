#version 450
// Winograd F(M×M, 3×3), step 1 of 3 (see common/winograd.glsl): the input transform. One
// invocation per (tile, input channel): loads the tile's T×T input patch (zero outside the
// image: the layer's padding), computes V = Bᵀ d B and writes its T² values to
// V[position][channel][tile] (rows of tiles_pad tiles; tiles past the last real one are written
// as zeros, so the matrix products read only finite values).
#include "common/winograd.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint M = 2;  // outputs per tile side: 2 or 4
const uint T = M + 2u;

// The input: a storage buffer, or a texel buffer in cnn/winograd_input_texels (cnn/act_in.glsl).
#define ACT_IN 0
#include "cnn/act_in.glsl"
layout(std430, binding = 1) writeonly buffer Tiles { float tiles_out[]; };
layout(push_constant) uniform Push { WinogradParams p; };

void main() {
  // (channel, tile) numbered in one range, tiles fastest, so that workgroups fit the layer
  // (engine/cnn flat_groups: x, then y past the device's group count).
  const uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  const uint c = i / p.tiles_pad;
  const uint t = i - c * p.tiles_pad;
  if (c >= p.in_c) return;
  float d[T][T];
  for (uint i = 0u; i < T; ++i)
    for (uint j = 0u; j < T; ++j) d[i][j] = 0.0f;
  if (t < p.tiles) {
    const uint ty = t / p.tiles_x;
    const uint tx = t - ty * p.tiles_x;
    const int y0 = int(ty * M) - int(p.pad);
    const int x0 = int(tx * M) - int(p.pad);
    const int last_x = int(p.in_w) - 1;
    const uint plane = c * p.in_h * p.in_w;
    for (uint i = 0u; i < T; ++i) {
      const int y = y0 + int(i);
      if (y < 0 || y >= int(p.in_h)) continue;
      const uint row = plane + uint(y) * p.in_w;
      for (uint j = 0u; j < T; ++j) {
        const int x = x0 + int(j);
        const float v = act_load(row + uint(clamp(x, 0, last_x)));
        d[i][j] = (x >= 0 && x <= last_x) ? v : 0.0f;
      }
    }
  }
  // e = Bᵀ d, then V = e B (V[i][j] = Σ_k e[i][k] Bᵀ[j][k]); the same order as winograd_conv_cpu.
  float e[T][T];
  for (uint i = 0u; i < T; ++i)
    for (uint j = 0u; j < T; ++j) {
      float s = 0.0f;
      for (uint k = 0u; k < T; ++k) s += winograd_bt(M, i, k) * d[k][j];
      e[i][j] = s;
    }
  const uint position_stride = p.in_c * p.tiles_pad;
  const uint base = c * p.tiles_pad + t;
  for (uint i = 0u; i < T; ++i)
    for (uint j = 0u; j < T; ++j) {
      float s = 0.0f;
      for (uint k = 0u; k < T; ++k) s += e[i][k] * winograd_bt(M, j, k);
      tiles_out[base + (i * T + j) * position_stride] = s;
    }
}

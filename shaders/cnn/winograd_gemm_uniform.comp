#version 450
// Winograd F(M×M, 3×3), step 2 of 3, with the transformed tiles V also read through uniform
// buffers (see cnn/winograd_gemm for the products and the register block). On lavapipe a
// storage-buffer load is a loop over the SIMD lanes with a branch per lane, while a uniform load
// at a per-lane offset is one gather: V is what every invocation loads per input channel. A
// uniform binding holds at most maxUniformBufferRange bytes, so a dispatch does SLOTS positions ξ,
// each with two bindings: its weights U[ξ] (all 8-channel blocks) and its tiles V[ξ] (all input
// channels); the host uses this kernel only where both fit (and their offsets are aligned), and
// cnn/winograd_gemm elsewhere. Workgroup row gl_WorkGroupID.y = (slot, output block): uniform,
// so the slot switch runs one copy of the loop. (llvmpipe 22.3 still loads the weights lane by
// lane: an offset from the channel loop is not one it proves uniform; see TEXELS below.)
#include "common/winograd.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint PX = 8;              // tiles per invocation: 4, 8 or 16
layout(constant_id = 4) const uint WEIGHT_VECS = 4096;  // vec4s of one position's weights
layout(constant_id = 5) const uint TILE_VECS = 4096;    // vec4s of one position's tiles
const uint SLOTS = 6u;  // positions per dispatch: 12 uniform bindings, what Vulkan guarantees per stage

#ifdef TEXELS
// The texel variant (cnn/winograd_gemm_uniform_texels): the weights of every position and the
// tiles V of every position through two RGBA32F texel buffers, so that one dispatch does all T²
// positions (workgroup rows: position, or (position, output block)). On llvmpipe a uniform load
// at an offset it cannot prove uniform (one from the channel loop) is 8 scalar loads and inserts
// per component, a texel one 16-byte load per lane (benchmarks/RESULTS.md, "Eighth round").
layout(binding = 0) uniform samplerBuffer weight_texels;  // chunk (ξ, block) at (ξ·oc_blocks + block)·chunk_vecs
layout(binding = 1) uniform samplerBuffer tile_texels;    // V[ξ][c][tile] as vec4s of 4 tiles
layout(std430, binding = 2) writeonly buffer Products { vec4 products4[]; };
#else
layout(std140, binding = 0) uniform Weights0 { vec4 w[WEIGHT_VECS]; } u0;
layout(std140, binding = 1) uniform Weights1 { vec4 w[WEIGHT_VECS]; } u1;
layout(std140, binding = 2) uniform Weights2 { vec4 w[WEIGHT_VECS]; } u2;
layout(std140, binding = 3) uniform Weights3 { vec4 w[WEIGHT_VECS]; } u3;
layout(std140, binding = 4) uniform Weights4 { vec4 w[WEIGHT_VECS]; } u4;
layout(std140, binding = 5) uniform Weights5 { vec4 w[WEIGHT_VECS]; } u5;
layout(std140, binding = 6) uniform Tiles0 { vec4 v[TILE_VECS]; } v0;
layout(std140, binding = 7) uniform Tiles1 { vec4 v[TILE_VECS]; } v1;
layout(std140, binding = 8) uniform Tiles2 { vec4 v[TILE_VECS]; } v2;
layout(std140, binding = 9) uniform Tiles3 { vec4 v[TILE_VECS]; } v3;
layout(std140, binding = 10) uniform Tiles4 { vec4 v[TILE_VECS]; } v4;
layout(std140, binding = 11) uniform Tiles5 { vec4 v[TILE_VECS]; } v5;
layout(std430, binding = 12) writeonly buffer Products { vec4 products4[]; };
#endif
layout(push_constant) uniform Push { WinogradParams p; };  // chunk_base: the first position

layout(constant_id = 6) const uint FLAT = 0;  // 1: x numbers (output block, tile block) pairs

void main() {
  // FLAT = 0: workgroup row y = (slot, output block), x = tile blocks. FLAT = 1: y = slot, x =
  // (output block, tile block), tile blocks fastest: for layers with few tiles (the 1/8 and
  // 1/16 stages: 5 blocks of tiles) workgroups then fill whole subgroups; the host picks the
  // mapping with fewer idle lanes.
  const uint tile_blocks = p.tiles_pad / PX;
  uint slot, block, tb;
  if (FLAT != 0u) {
    slot = gl_WorkGroupID.y;
    block = gl_GlobalInvocationID.x / tile_blocks;
    tb = gl_GlobalInvocationID.x - block * tile_blocks;
    if (block >= p.oc_blocks) return;
  } else {
    slot = gl_WorkGroupID.y / p.oc_blocks;
    block = gl_WorkGroupID.y - slot * p.oc_blocks;
    tb = gl_GlobalInvocationID.x;
    if (tb >= tile_blocks) return;
  }
  const uint t0 = tb * PX;
  const uint xi = p.chunk_base + slot;

  vec4 acc[PX][2];
  for (uint x = 0u; x < PX; ++x) {
    acc[x][0] = vec4(0.0f);
    acc[x][1] = vec4(0.0f);
  }
  const uint row_vecs = p.tiles_pad / 4u;
#ifdef TEXELS
  // Every position in one view (chunk_base 0, slot = position).
  const uint vi0 = xi * p.in_c * row_vecs + t0 / 4u;
  const uint wi0 = (xi * p.oc_blocks + block) * p.chunk_vecs;
#else
  const uint vi0 = t0 / 4u;
  const uint wi0 = block * p.chunk_vecs;
#endif
  // The products over the input channels; WL(i) and VL(i) load vec4 i of this position's
  // weights and tiles.
#define SEMAP_WINOGRAD_PRODUCTS(WL, VL)                              \
  {                                                                  \
    uint vi = vi0;                                                   \
    uint wi = wi0;                                                   \
    for (uint c = 0u; c < p.in_c; ++c, vi += row_vecs, wi += 2u) {   \
      float t[PX];                                                   \
      for (uint q = 0u; q < PX / 4u; ++q) {                          \
        const vec4 a = VL(vi + q);                                   \
        t[4u * q] = a.x;                                             \
        t[4u * q + 1u] = a.y;                                        \
        t[4u * q + 2u] = a.z;                                        \
        t[4u * q + 3u] = a.w;                                        \
      }                                                              \
      const vec4 w0 = WL(wi);                                        \
      const vec4 w1 = WL(wi + 1u);                                   \
      for (uint x = 0u; x < PX; ++x) {                               \
        acc[x][0] += t[x] * w0;                                      \
        acc[x][1] += t[x] * w1;                                      \
      }                                                              \
    }                                                                \
  }
#ifdef TEXELS
#define WT(i) texelFetch(weight_texels, int(i))
#define VT(i) texelFetch(tile_texels, int(i))
  SEMAP_WINOGRAD_PRODUCTS(WT, VT)
#else
#define W0(i) u0.w[i]
#define W1(i) u1.w[i]
#define W2(i) u2.w[i]
#define W3(i) u3.w[i]
#define W4(i) u4.w[i]
#define W5(i) u5.w[i]
#define V0(i) v0.v[i]
#define V1(i) v1.v[i]
#define V2(i) v2.v[i]
#define V3(i) v3.v[i]
#define V4(i) v4.v[i]
#define V5(i) v5.v[i]
  switch (slot) {
    case 0u: SEMAP_WINOGRAD_PRODUCTS(W0, V0) break;
    case 1u: SEMAP_WINOGRAD_PRODUCTS(W1, V1) break;
    case 2u: SEMAP_WINOGRAD_PRODUCTS(W2, V2) break;
    case 3u: SEMAP_WINOGRAD_PRODUCTS(W3, V3) break;
    case 4u: SEMAP_WINOGRAD_PRODUCTS(W4, V4) break;
    default: SEMAP_WINOGRAD_PRODUCTS(W5, V5) break;
  }
#endif
  const uint first_row = xi * p.out_cp + block * 8u;
  for (uint j = 0u; j < 2u; ++j)
    for (uint cc = 0u; cc < 4u; ++cc) {
      const uint out_vec = ((first_row + j * 4u + cc) * p.tiles_pad + t0) / 4u;
      for (uint q = 0u; q < PX / 4u; ++q)
        products4[out_vec + q] =
            vec4(acc[4u * q][j][cc], acc[4u * q + 1u][j][cc], acc[4u * q + 2u][j][cc], acc[4u * q + 3u][j][cc]);
    }
}

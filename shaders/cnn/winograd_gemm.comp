#version 450
// Winograd F(M×M, 3×3), step 2 of 3 (see common/winograd.glsl): the T² matrix products
// M[ξ][o][t] = Σ_c U[ξ][o][c] · V[ξ][c][t]. The work is cut into chunks, one per (position ξ,
// block of 8 output channels). The weights come from uniform buffers (on lavapipe a uniform
// load at a workgroup-uniform offset is one scalar load, while a storage-buffer load is a loop
// over the SIMD lanes, as in cnn/conv2d_uniform); one binding holds at most
// maxUniformBufferRange bytes, so a dispatch binds RANGES ranges of CHUNKS_PER_RANGE chunks each
// (RANGES · CHUNKS_PER_RANGE chunks per dispatch: a 128→128 F(4×4) layer's 36 positions × 16
// blocks take 5 dispatches instead of 36), one chunk per workgroup row (gl_WorkGroupID.y: uniform,
// so every weight load and the range switch are too). Each invocation computes PX consecutive
// tiles × 8 output channels (the register block measured best for cnn/conv2d_uniform): per input
// channel PX/4 vec4 loads of V and 2 vec4 weights feed 8·PX multiply-adds. V's rows hold
// tiles_pad tiles, a multiple of PX: no bounds checks.
#include "common/winograd.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint PX = 8;              // tiles per invocation: 4, 8 or 16
layout(constant_id = 4) const uint WEIGHT_VECS = 4096;      // vec4s of one bound weight range (<= 64 KiB)
layout(constant_id = 5) const uint CHUNKS_PER_RANGE = 1;
const uint RANGES = 8u;  // weight bindings per dispatch (Vulkan guarantees 12 uniform buffers per stage)

layout(std430, binding = 0) readonly buffer Tiles { vec4 tiles4[]; };
layout(std140, binding = 1) uniform Weights0 { vec4 w[WEIGHT_VECS]; } u0;
layout(std140, binding = 2) uniform Weights1 { vec4 w[WEIGHT_VECS]; } u1;
layout(std140, binding = 3) uniform Weights2 { vec4 w[WEIGHT_VECS]; } u2;
layout(std140, binding = 4) uniform Weights3 { vec4 w[WEIGHT_VECS]; } u3;
layout(std140, binding = 5) uniform Weights4 { vec4 w[WEIGHT_VECS]; } u4;
layout(std140, binding = 6) uniform Weights5 { vec4 w[WEIGHT_VECS]; } u5;
layout(std140, binding = 7) uniform Weights6 { vec4 w[WEIGHT_VECS]; } u6;
layout(std140, binding = 8) uniform Weights7 { vec4 w[WEIGHT_VECS]; } u7;
layout(std430, binding = 9) writeonly buffer Products { vec4 products4[]; };
layout(push_constant) uniform Push { WinogradParams p; };

void main() {
  const uint t0 = gl_GlobalInvocationID.x * PX;
  if (t0 >= p.tiles_pad) return;
  const uint local_chunk = gl_WorkGroupID.y;
  const uint chunk = p.chunk_base + local_chunk;
  const uint xi = chunk / p.oc_blocks;
  const uint block = chunk - xi * p.oc_blocks;

  vec4 acc[PX][2];
  for (uint x = 0u; x < PX; ++x) {
    acc[x][0] = vec4(0.0f);
    acc[x][1] = vec4(0.0f);
  }
  const uint row_vecs = p.tiles_pad / 4u;
  const uint vi0 = (xi * p.in_c * p.tiles_pad + t0) / 4u;
  const uint range = local_chunk / CHUNKS_PER_RANGE;
  const uint wi0 = (local_chunk - range * CHUNKS_PER_RANGE) * p.chunk_vecs;
  // One copy of the channel loop per binding; `range` is uniform, so one copy runs.
#define SEMAP_WINOGRAD_PRODUCTS(U)                                   \
  {                                                                  \
    uint vi = vi0;                                                   \
    uint wi = wi0;                                                   \
    for (uint c = 0u; c < p.in_c; ++c, vi += row_vecs, wi += 2u) {   \
      float v[PX];                                                   \
      for (uint q = 0u; q < PX / 4u; ++q) {                          \
        const vec4 a = tiles4[vi + q];                               \
        v[4u * q] = a.x;                                             \
        v[4u * q + 1u] = a.y;                                        \
        v[4u * q + 2u] = a.z;                                        \
        v[4u * q + 3u] = a.w;                                        \
      }                                                              \
      const vec4 w0 = U.w[wi];                                       \
      const vec4 w1 = U.w[wi + 1u];                                  \
      for (uint x = 0u; x < PX; ++x) {                               \
        acc[x][0] += v[x] * w0;                                      \
        acc[x][1] += v[x] * w1;                                      \
      }                                                              \
    }                                                                \
  }
  switch (range) {
    case 0u: SEMAP_WINOGRAD_PRODUCTS(u0) break;
    case 1u: SEMAP_WINOGRAD_PRODUCTS(u1) break;
    case 2u: SEMAP_WINOGRAD_PRODUCTS(u2) break;
    case 3u: SEMAP_WINOGRAD_PRODUCTS(u3) break;
    case 4u: SEMAP_WINOGRAD_PRODUCTS(u4) break;
    case 5u: SEMAP_WINOGRAD_PRODUCTS(u5) break;
    case 6u: SEMAP_WINOGRAD_PRODUCTS(u6) break;
    default: SEMAP_WINOGRAD_PRODUCTS(u7) break;
  }
  // M[ξ][o][t]: rows of tiles_pad tiles, written as vec4s of 4 consecutive tiles.
  const uint first_row = xi * p.out_cp + block * 8u;
  for (uint j = 0u; j < 2u; ++j)
    for (uint cc = 0u; cc < 4u; ++cc) {
      const uint out_vec = ((first_row + j * 4u + cc) * p.tiles_pad + t0) / 4u;
      for (uint q = 0u; q < PX / 4u; ++q)
        products4[out_vec + q] =
            vec4(acc[4u * q][j][cc], acc[4u * q + 1u][j][cc], acc[4u * q + 2u][j][cc], acc[4u * q + 3u][j][cc]);
    }
}

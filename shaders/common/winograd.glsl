// Winograd F(m×m, 3×3) convolution (Lavin & Gray 2016), m = 2 or 4: the transform matrices and
// the push constants of cnn/winograd_input, cnn/winograd_gemm and cnn/winograd_output, shared by
// the kernels and their CPU reference (engine/cnn/winograd.cpp), so both use the same numbers.
// A tile of m×m outputs needs a T×T input patch d (T = m + 2); with U = G g Gᵀ (the 3×3 filter,
// transformed once on the host) and V = Bᵀ d B, the outputs are Aᵀ (U ⊙ V) A, and the sum over
// input channels of U ⊙ V is T² independent matrix products (channels out × channels in times
// channels in × tiles): T² multiplies per tile instead of 9·m².
//   F(2×2, 3×3): interpolation points 0, 1, −1, ∞; 16 products per 4 outputs (2.25× fewer).
//   F(4×4, 3×3): points 0, ±1, ±2, ∞; 36 per 16 outputs (4× fewer), entries up to 8 in Aᵀ and
//   5 in Bᵀ, hence a larger rounding error (measured in tests/cnn).
#ifndef SEMAP_COMMON_WINOGRAD_GLSL
#define SEMAP_COMMON_WINOGRAD_GLSL
#include "common/shared.glsl"

struct WinogradParams {
  uint in_c;
  uint in_h;
  uint in_w;
  uint pad;          // symmetric zero padding
  uint out_c;
  uint out_h;
  uint out_w;
  uint tiles_x;      // tiles per output row: ceil(out_w / m)
  uint tiles;        // tiles_x · ceil(out_h / m)
  uint tiles_pad;    // tiles rounded up to whole GEMM blocks: the row length of V and M
  uint out_cp;       // output channels rounded up to whole 8-channel blocks (rows of M per position)
  uint oc_blocks;    // out_cp / 8
  uint chunk_base;   // cnn/winograd_gemm: first (position, channel block) chunk of this dispatch
  uint chunk_vecs;   // vec4s from one chunk's weights to the next in the uniform buffer
  uint pad0;
  uint pad1;
};

// Bᵀ (T×T) and Aᵀ (m×T), row-major.
const float WINOGRAD_BT2[16] = {1.0f, 0.0f, -1.0f, 0.0f,   //
                                0.0f, 1.0f, 1.0f, 0.0f,    //
                                0.0f, -1.0f, 1.0f, 0.0f,   //
                                0.0f, 1.0f, 0.0f, -1.0f};
const float WINOGRAD_AT2[8] = {1.0f, 1.0f, 1.0f, 0.0f,  //
                               0.0f, 1.0f, -1.0f, -1.0f};
const float WINOGRAD_BT4[36] = {4.0f, 0.0f, -5.0f, 0.0f, 1.0f, 0.0f,    //
                                0.0f, -4.0f, -4.0f, 1.0f, 1.0f, 0.0f,   //
                                0.0f, 4.0f, -4.0f, -1.0f, 1.0f, 0.0f,   //
                                0.0f, -2.0f, -1.0f, 2.0f, 1.0f, 0.0f,   //
                                0.0f, 2.0f, -1.0f, -2.0f, 1.0f, 0.0f,   //
                                0.0f, 4.0f, 0.0f, -5.0f, 0.0f, 1.0f};
const float WINOGRAD_AT4[24] = {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 0.0f,    //
                                0.0f, 1.0f, -1.0f, 2.0f, -2.0f, 0.0f,  //
                                0.0f, 1.0f, 1.0f, 4.0f, 4.0f, 0.0f,    //
                                0.0f, 1.0f, -1.0f, 8.0f, -8.0f, 1.0f};
// G (T×3) is only needed on the host, which transforms the filters once in double precision
// (engine/cnn/winograd.cpp; F(4×4, 3×3)'s G has entries 1/4, 1/6, 1/12, 1/24).

// Entries by (m, row, column); with m, row and column constant (specialization constant and
// unrolled loops) each call folds to a literal, and products with 0 and 1 fold away.
SEMAP_FN float winograd_bt(uint m, uint i, uint j) {
  return m == 4u ? WINOGRAD_BT4[i * 6u + j] : WINOGRAD_BT2[i * 4u + j];
}
SEMAP_FN float winograd_at(uint m, uint i, uint j) {
  return m == 4u ? WINOGRAD_AT4[i * 6u + j] : WINOGRAD_AT2[i * 4u + j];
}

#endif

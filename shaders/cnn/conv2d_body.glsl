// The body of cnn/conv2d and cnn/conv2d_uniform (see conv2d.comp): the including shader
// declares act_load, act_load4, WEIGHT(i) (vec4 i of the weights), bias, residual, act_out, the
// push constants p, and defines OUTPUT_BLOCK (this invocation's output-channel block) and
// WEIGHT_BASE (the vec4 index of that block's weights), and VEC4_ROWS (read input rows as vec4s
// through act_load4, the same tensor as vec4s; the host sets it only where rows and the row
// segments of a block are 4-aligned, with ROW_PAD equal to p.pad). Inputs are read through
// act_load and act_load4 (cnn/act_in.glsl: storage or texel buffers). With SEMAP_HALF_WEIGHTS
// defined, the shader also declares weights_h (the same weights as fp16 pairs) and the constant
// HALF_WEIGHTS selects them.
const uint SPAN = (PX - 1u) * STRIDE + K;  // input columns one output row block touches
const uint ROW_VECS = (SPAN + 4u + 3u) / 4u;  // VEC4_ROWS: vec4s from ox0·STRIDE - 4 covering the span

void main() {
  // x: pixel blocks of the whole output plane, row-major, so lanes are not wasted at row
  // ends; OUTPUT_BLOCK: the output channel block (uniform across a workgroup).
  const uint blocks_per_row = (p.out_w + PX - 1u) / PX;
  const uint block = gl_GlobalInvocationID.x;
  const uint oy = block / blocks_per_row;
  const uint ox0 = (block - oy * blocks_per_row) * PX;
  const uint ob = OUTPUT_BLOCK;
  if (oy >= p.out_h || ob >= p.oc_blocks) return;

  vec4 acc[PX][OCV];
  for (uint j = 0u; j < OCV; ++j) {
    const vec4 b = bias[ob * OCV + j];
    for (uint x = 0u; x < PX; ++x) acc[x][j] = b;
  }

  const int ix0 = int(ox0 * STRIDE) - int(p.pad);
  const int iy0 = int(oy * STRIDE) - int(p.pad);
  const int last_x = int(p.in_w) - 1;
  uint wi = WEIGHT_BASE;
  for (uint ic = 0u; ic < p.in_c; ++ic) {
    const uint plane = ic * p.in_h * p.in_w;
    for (uint ky = 0u; ky < K; ++ky, wi += K * OCV) {
      const int iy = iy0 + int(ky);
      if (iy < 0 || iy >= int(p.in_h)) continue;
      const uint row_base = plane + uint(iy) * p.in_w;
      float row[SPAN];
      if (VEC4_ROWS != 0u) {
        // Aligned rows (width and ox0·STRIDE multiples of 4, pad <= 4): the row segment from
        // ox0·STRIDE - 4 comes as whole vec4s, each inside or outside the row as a whole.
        const int first = int(ox0 * STRIDE / 4u) - 1;
        const int last_vec = int(p.in_w / 4u) - 1;
        const uint vec_base = row_base / 4u;
        vec4 seg[ROW_VECS];
        for (uint t = 0u; t < ROW_VECS; ++t) {
          const int v = first + int(t);
          const vec4 q = act_load4(vec_base + uint(clamp(v, 0, last_vec)));
          seg[t] = (v >= 0 && v <= last_vec) ? q : vec4(0.0f);
        }
        for (uint s = 0u; s < SPAN; ++s) {
          const uint f = s + 4u - ROW_PAD;  // constant after unrolling: a register pick
          row[s] = seg[f / 4u][f % 4u];
        }
      } else {
        for (uint s = 0u; s < SPAN; ++s) {
          const int ix = ix0 + int(s);
          const float v = act_load(row_base + uint(clamp(ix, 0, last_x)));
          row[s] = (ix >= 0 && ix <= last_x) ? v : 0.0f;
        }
      }
#ifdef SEMAP_HALF_WEIGHTS
      if (HALF_WEIGHTS != 0u) {
        // fp16 weights: one uvec4 holds a tap's 8 channels (OCV == 2, the host checks).
        for (uint kx = 0u; kx < K; ++kx) {
          const uvec4 h = weights_h[(wi + kx * OCV) / 2u];
          const vec4 w0 = vec4(unpackHalf2x16(h.x), unpackHalf2x16(h.y));
          const vec4 w1 = vec4(unpackHalf2x16(h.z), unpackHalf2x16(h.w));
          for (uint x = 0u; x < PX; ++x) {
            acc[x][0] += row[x * STRIDE + kx] * w0;
            acc[x][1] += row[x * STRIDE + kx] * w1;
          }
        }
        continue;
      }
#endif
      for (uint kx = 0u; kx < K; ++kx)
        for (uint j = 0u; j < OCV; ++j) {
          const vec4 w = WEIGHT(wi + kx * OCV + j);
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

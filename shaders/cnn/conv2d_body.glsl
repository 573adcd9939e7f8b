// The body of cnn/conv2d and cnn/conv2d_uniform (see conv2d.comp): the including shader
// declares act_in, weights, bias, residual, act_out, the push constants p, and defines
// OUTPUT_BLOCK (this invocation's output-channel block) and WEIGHT_BASE (the vec4 index of
// that block's weights in `weights`).
const uint SPAN = (PX - 1u) * STRIDE + K;  // input columns one output row block touches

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

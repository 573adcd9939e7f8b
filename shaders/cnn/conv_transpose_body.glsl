// The body of cnn/conv_transpose and cnn/conv_transpose_uniform (see conv_transpose.comp):
// the including shader declares act_load (cnn/act_in.glsl), WEIGHT(i) (vec4 i of the weights),
// bias, act_out, the push constants p, and defines OUTPUT_BLOCK and WEIGHT_BASE as
// cnn/conv2d_body.glsl does.
const uint T = (K + STRIDE - 1u) / STRIDE;  // taps per axis within one phase
const uint SPAN = PX + T - 1u;

void main() {
  // z: the output phase (row phase ry, column phase rx), one per workgroup layer, so the taps
  // each invocation uses, and so every weight index and branch below, are the same across the
  // workgroup (on lavapipe: one scalar load per weight instead of a gather, no divergent
  // branches). x: blocks of PX same-phase outputs, ordered by phase row, then block.
  const uint phase = gl_WorkGroupID.z;
  const uint ry = phase / STRIDE;
  const uint rx = phase - ry * STRIDE;
  const uint phase_w = (p.out_w + STRIDE - 1u) / STRIDE;
  const uint blocks = (phase_w + PX - 1u) / PX;
  const uint id = gl_GlobalInvocationID.x;
  const uint r = id / blocks;
  const uint oy = ry + STRIDE * r;
  const uint m0 = (id - r * blocks) * PX;  // first phase column
  const uint ob = OUTPUT_BLOCK;
  if (oy >= p.out_h || ob >= p.oc_blocks) return;

  vec4 acc[PX][OCV];
  for (uint j = 0u; j < OCV; ++j) {
    const vec4 b = bias[ob * OCV + j];
    for (uint x = 0u; x < PX; ++x) acc[x][j] = b;
  }

  // Rows: ky = ky0 + S·t reads iy = iy0 - t. Columns: output ox = rx + S·(m0 + x) with
  // kx = kx0 + S·t reads ix = ix0 + x - t.
  const uint ky0 = (ry + p.pad) % STRIDE;  // = (oy + pad) mod STRIDE, from uniform values
  const int iy0 = int((oy + p.pad - ky0) / STRIDE);
  const uint kx0 = (rx + p.pad) % STRIDE;
  const int ix0 = int((rx + STRIDE * m0 + p.pad - kx0) / STRIDE);
  const int last_x = int(p.in_w) - 1;
  for (uint ic = 0u; ic < p.in_c; ++ic) {
    const uint plane = ic * p.in_h * p.in_w;
    const uint wic = WEIGHT_BASE + ic * K * K * OCV;
    for (uint ty = 0u; ty < T; ++ty) {
      const uint ky = ky0 + STRIDE * ty;
      const int iy = iy0 - int(ty);
      if (ky >= K || iy < 0 || iy >= int(p.in_h)) continue;
      // row[s] holds ix = ix0 - (T - 1) + s.
      float row[SPAN];
      for (uint s = 0u; s < SPAN; ++s) {
        const int ix = ix0 - int(T - 1u) + int(s);
        const float v = act_load(plane + uint(iy) * p.in_w + uint(clamp(ix, 0, last_x)));
        row[s] = (ix >= 0 && ix <= last_x) ? v : 0.0f;
      }
      for (uint tx = 0u; tx < T; ++tx) {
        const uint kx = kx0 + STRIDE * tx;
        if (kx >= K) continue;
        for (uint j = 0u; j < OCV; ++j) {
          const vec4 w = WEIGHT(wic + (ky * K + kx) * OCV + j);
          for (uint x = 0u; x < PX; ++x) acc[x][j] += row[x + T - 1u - tx] * w;
        }
      }
    }
  }

  const uint plane_out = p.out_h * p.out_w;
  for (uint x = 0u; x < PX; ++x) {
    const uint ox = rx + STRIDE * (m0 + x);
    if (ox >= p.out_w) break;
    for (uint j = 0u; j < OCV; ++j)
      for (uint c = 0u; c < 4u; ++c) {
        const uint oc = (ob * OCV + j) * 4u + c;
        if (oc >= p.out_c) break;
        float v = acc[x][j][c];
        if (RELU != 0u) v = max(v, 0.0f);
        act_out[oc * plane_out + oy * p.out_w + ox] = v;
      }
  }
}

#version 450
// Max pooling, K×K window with stride; padded positions never win (they are skipped, as ONNX
// MaxPool defines). Each invocation does PX consecutive outputs of a row and loads the input
// rows their windows span once (a storage-buffer load is a loop over the SIMD lanes on
// lavapipe: 3 rows × 9 floats for 4 outputs of a 3×3 stride-2 pool instead of 4 × 9); where
// rows are 4-aligned (VEC4_ROWS, set by the host) they come as vec4s, 3 per row.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint K = 3;
layout(constant_id = 4) const uint STRIDE = 2;
layout(constant_id = 5) const uint PAD = 1;
// Rows as vec4s: input width and PX·STRIDE multiples of 4, PAD <= 4 (the host checks).
layout(constant_id = 6) const uint VEC4_ROWS = 0;
// The input at binding 0 (floats) and 2 (the same bytes as vec4s): storage buffers, or texel
// buffers in cnn/max_pool_texels (cnn/act_in.glsl).
#define ACT_IN 0
#define ACT_IN4 2
#include "cnn/act_in.glsl"
layout(std430, binding = 1) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { PoolParams p; };

const uint PX = 4u;
const uint SPAN = (PX - 1u) * STRIDE + K;     // input columns of PX windows
const uint ROW_VECS = (SPAN + 4u + 3u) / 4u;  // VEC4_ROWS: vec4s from the first window's x - 4
const float LOWEST = -3.402823466e38f;

void main() {
  const uvec3 g = gl_GlobalInvocationID;
  const uint ox0 = g.x * PX;
  if (ox0 >= p.out_w || g.y >= p.out_h || g.z >= p.c) return;
  const int y0 = int(g.y * STRIDE) - int(PAD);
  const int x0 = int(ox0 * STRIDE) - int(PAD);
  const int last_x = int(p.in_w) - 1;
  const uint plane = g.z * p.in_h * p.in_w;
  float m[PX];
  for (uint x = 0u; x < PX; ++x) m[x] = LOWEST;
  for (uint dy = 0u; dy < K; ++dy) {
    const int y = y0 + int(dy);
    if (y < 0 || y >= int(p.in_h)) continue;
    const uint row_base = plane + uint(y) * p.in_w;
    float row[SPAN];
    if (VEC4_ROWS != 0u) {
      const int first = int(ox0 * STRIDE / 4u) - 1;
      const int last_vec = int(p.in_w / 4u) - 1;
      vec4 seg[ROW_VECS];
      for (uint t = 0u; t < ROW_VECS; ++t) {
        const int v = first + int(t);
        const vec4 q = act_load4(row_base / 4u + uint(clamp(v, 0, last_vec)));
        seg[t] = (v >= 0 && v <= last_vec) ? q : vec4(LOWEST);
      }
      for (uint s = 0u; s < SPAN; ++s) {
        const uint f = s + 4u - PAD;  // constant after unrolling: a register pick
        row[s] = seg[f / 4u][f % 4u];
      }
    } else {
      for (uint s = 0u; s < SPAN; ++s) {
        const int ix = x0 + int(s);
        const float v = act_load(row_base + uint(clamp(ix, 0, last_x)));
        row[s] = (ix >= 0 && ix <= last_x) ? v : LOWEST;
      }
    }
    for (uint x = 0u; x < PX; ++x)
      for (uint kx = 0u; kx < K; ++kx) m[x] = max(m[x], row[x * STRIDE + kx]);
  }
  for (uint x = 0u; x < PX; ++x)
    if (ox0 + x < p.out_w) act_out[(g.z * p.out_h + g.y) * p.out_w + ox0 + x] = m[x];
}

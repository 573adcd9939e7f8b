#version 450
// Transposed convolution (the FCN upsampling "deconvolution"): output (oc, oy, ox) sums
// in(ic, iy, ix)·w(ic, oc, ky, kx) over every input position with oy = iy·S - pad + ky and
// ox = ix·S - pad + kx. Written as a gather so each output is owned by one invocation (no
// atomics): for each ky only the taps with (oy + pad - ky) divisible by S contribute. Each
// invocation computes one output pixel for 4·OCV channels; weights are packed by the host as
// [oc_block][ic][ky][kx][OCV] vec4s. Bias, then optional ReLU.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint K = 4;
layout(constant_id = 4) const uint STRIDE = 2;
layout(constant_id = 5) const uint OCV = 1;
layout(constant_id = 6) const uint RELU = 0;

layout(std430, binding = 0) readonly buffer ActIn { float act_in[]; };
layout(std430, binding = 1) readonly buffer Weights { vec4 weights[]; };
layout(std430, binding = 2) readonly buffer Bias { vec4 bias[]; };
layout(std430, binding = 3) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvParams p; };

void main() {
  const uint pixel = gl_GlobalInvocationID.x;  // row-major over the output plane
  const uint oy = pixel / p.out_w;
  const uint ox = pixel - oy * p.out_w;
  const uint ob = gl_GlobalInvocationID.y;
  if (oy >= p.out_h || ob >= p.oc_blocks) return;

  vec4 acc[OCV];
  for (uint j = 0u; j < OCV; ++j) acc[j] = bias[ob * OCV + j];

  const int ty = int(oy + p.pad);
  const int tx = int(ox + p.pad);
  for (uint ic = 0u; ic < p.in_c; ++ic) {
    const uint plane = ic * p.in_h * p.in_w;
    const uint wic = (ob * p.in_c + ic) * K * K * OCV;
    for (uint ky = 0u; ky < K; ++ky) {
      const int ny = ty - int(ky);
      if (ny < 0 || ny % int(STRIDE) != 0) continue;
      const int iy = ny / int(STRIDE);
      if (iy >= int(p.in_h)) continue;
      for (uint kx = 0u; kx < K; ++kx) {
        const int nx = tx - int(kx);
        if (nx < 0 || nx % int(STRIDE) != 0) continue;
        const int ix = nx / int(STRIDE);
        if (ix >= int(p.in_w)) continue;
        const float v = act_in[plane + uint(iy) * p.in_w + uint(ix)];
        for (uint j = 0u; j < OCV; ++j) acc[j] += v * weights[wic + (ky * K + kx) * OCV + j];
      }
    }
  }

  const uint plane_out = p.out_h * p.out_w;
  for (uint j = 0u; j < OCV; ++j)
    for (uint c = 0u; c < 4u; ++c) {
      const uint oc = (ob * OCV + j) * 4u + c;
      if (oc >= p.out_c) break;
      float v = acc[j][c];
      if (RELU != 0u) v = max(v, 0.0f);
      act_out[oc * plane_out + oy * p.out_w + ox] = v;
    }
}

#version 450
// Transposed convolution (the FCN upsampling "deconvolution"): output (oc, oy, ox) sums
// in(ic, iy, ix)·w(ic, oc, ky, kx) over every tap with oy = iy·S - pad + ky and
// ox = ix·S - pad + kx. Written as a gather, one owner per output (no atomics), split into
// the S×S output phases: outputs with the same (oy + pad) mod S and (ox + pad) mod S use the
// same taps ky = ry + S·t, so within a phase the transposed convolution is an ordinary
// T×T convolution (T = ceil(K / S)) of the input, with no per-tap divisibility test. Each
// invocation computes PX outputs of one phase along x (S apart) for 4·OCV channels, the input
// row loaded once for its T taps. Weights are packed by the host as
// [oc_block][ic][ky][kx][OCV] vec4s. Bias, then optional ReLU.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint K = 4;
layout(constant_id = 4) const uint STRIDE = 2;
layout(constant_id = 5) const uint OCV = 2;
layout(constant_id = 6) const uint RELU = 0;
layout(constant_id = 7) const uint PX = 4;

layout(std430, binding = 0) readonly buffer ActIn { float act_in[]; };
float act_load(uint i) { return act_in[i]; }
layout(std430, binding = 1) readonly buffer Weights { vec4 weights[]; };
#define WEIGHT(i) weights[i]
layout(std430, binding = 2) readonly buffer Bias { vec4 bias[]; };
layout(std430, binding = 3) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvParams p; };

#define OUTPUT_BLOCK gl_GlobalInvocationID.y
#define WEIGHT_BASE (ob * p.in_c * K * K * OCV)
#include "cnn/conv_transpose_body.glsl"


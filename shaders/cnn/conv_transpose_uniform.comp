#version 450
// cnn/conv_transpose with one output-channel block's weights in a uniform buffer, one dispatch
// per block (as cnn/conv2d_uniform; the host checks the block fits maxUniformBufferRange).
//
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

// The input: a storage buffer, or a texel buffer in cnn/conv_transpose_uniform_texels (cnn/act_in.glsl).
#define ACT_IN 0
#include "cnn/act_in.glsl"
layout(constant_id = 8) const uint WEIGHT_VECS = 4096;  // vec4s of one block's weights (<= 64 KiB)
#ifdef TEXELS
// The texel variant reads the weights of every block through one RGBA32F texel buffer, workgroup
// row y doing block q.block + y (one dispatch per layer): llvmpipe loads a uniform buffer at an
// offset it cannot prove uniform (one from the channel loop) as 8 scalar loads and inserts per
// component, a texel as one 16-byte load per lane (benchmarks/RESULTS.md, "Eighth round").
layout(binding = 1) uniform samplerBuffer weight_texels;
#define WEIGHT(i) texelFetch(weight_texels, int(i))
#else
layout(std140, binding = 1) uniform Weights { vec4 weights[WEIGHT_VECS]; };
#define WEIGHT(i) weights[i]
#endif
layout(std430, binding = 2) readonly buffer Bias { vec4 bias[]; };
layout(std430, binding = 3) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvBlockParams q; };
#define p q.conv

#ifdef TEXELS
#define OUTPUT_BLOCK (q.block + gl_WorkGroupID.y)
#define WEIGHT_BASE (gl_WorkGroupID.y * q.block_vecs)
#else
#define OUTPUT_BLOCK q.block
#define WEIGHT_BASE 0u
#endif
#include "cnn/conv_transpose_body.glsl"


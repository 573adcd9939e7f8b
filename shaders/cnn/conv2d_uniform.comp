#version 450
// cnn/conv2d with the weights of output-channel blocks in a uniform buffer: each dispatch binds
// one range of as many whole blocks as fit maxUniformBufferRange (at most 64 KiB), one block per
// workgroup row (a 1×1 layer's 16 blocks in one dispatch instead of 16). On
// lavapipe a uniform-buffer load is one vector gather while a storage-buffer load is a loop
// over the SIMD lanes, and weight loads are most of this kernel's loads. Otherwise as below.
//
// Direct k×k convolution with stride and zero padding, batch norm already folded into the
// weights, bias, optional residual add and ReLU fused (in that order, as ResNet's
// conv-bn-add-relu). Register blocking: each invocation computes PX consecutive output pixels
// of one row for 4·OCV output channels, so every input value loaded feeds 4·OCV
// multiply-adds and every weight vec4 feeds PX. Weights are packed by the host as
// [oc_block][ic][ky][kx][OCV] vec4s, so the inner loop reads contiguous vec4s that are the
// same for the whole workgroup (gl_GlobalInvocationID.y is uniform). K, STRIDE, PX and OCV are
// specialization constants, so every loop below has constant bounds and unrolls.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint K = 3;
layout(constant_id = 4) const uint STRIDE = 1;
layout(constant_id = 5) const uint PX = 4;
layout(constant_id = 6) const uint OCV = 2;
layout(constant_id = 7) const uint RELU = 0;
layout(constant_id = 8) const uint RESIDUAL = 0;

layout(constant_id = 10) const uint VEC4_ROWS = 0;
layout(constant_id = 11) const uint ROW_PAD = 0;
// The input at binding 0 (floats) and 5 (the same bytes as vec4s): storage buffers, or texel
// buffers in the variant cnn/conv2d_uniform_texels (cnn/act_in.glsl).
#define ACT_IN 0
#define ACT_IN4 5
#include "cnn/act_in.glsl"
layout(constant_id = 9) const uint WEIGHT_VECS = 4096;  // vec4s of the bound range (<= 64 KiB)
layout(constant_id = 12) const uint HALF_WEIGHTS = 0;   // weights stored as fp16 (option)
#ifdef TEXELS
// The texel variant reads the weights through an RGBA32F texel buffer too, all blocks in one view
// (one dispatch per layer): llvmpipe loads a uniform buffer at an offset it cannot prove uniform
// (one from a loop counter) as 8 scalar loads and inserts per component, a texel as one 16-byte
// load per lane (benchmarks/RESULTS.md, "Eighth round"). No fp16 weights here (the host runs
// those through cnn/conv2d_uniform).
layout(binding = 1) uniform samplerBuffer weight_texels;
#define WEIGHT(i) texelFetch(weight_texels, int(i))
#else
layout(std140, binding = 1) uniform Weights { vec4 weights[WEIGHT_VECS]; };
// The same binding read as fp16: WEIGHT_VECS counts uvec4s of 8 halves then.
layout(std140, binding = 1) uniform WeightsHalf { uvec4 weights_h[WEIGHT_VECS]; };
#define SEMAP_HALF_WEIGHTS 1
#define WEIGHT(i) weights[i]
#endif
layout(std430, binding = 2) readonly buffer Bias { vec4 bias[]; };
layout(std430, binding = 3) readonly buffer Residual { float residual[]; };
layout(std430, binding = 4) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvBlockParams q; };
#define p q.conv

// Workgroup row y does block q.block + y, its weights q.block_vecs · y vec4s into the bound
// range or view (in float vec4s: twice that with fp16 weights, whose uvec4s hold 8 weights).
#define OUTPUT_BLOCK (q.block + gl_WorkGroupID.y)
#define WEIGHT_BASE (gl_WorkGroupID.y * q.block_vecs * (HALF_WEIGHTS != 0u ? 2u : 1u))
#include "cnn/conv2d_body.glsl"


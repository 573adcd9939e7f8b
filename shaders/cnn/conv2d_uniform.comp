#version 450
// cnn/conv2d with the weights of one output-channel block in a uniform buffer, one dispatch
// per block (the host binds each block's range; it must fit maxUniformBufferRange). On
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
layout(std430, binding = 0) readonly buffer ActIn { float act_in[]; };
layout(std430, binding = 0) readonly buffer ActIn4 { vec4 act_in4[]; };  // the same tensor as vec4s
layout(constant_id = 9) const uint WEIGHT_VECS = 4096;  // vec4s of one block's weights (<= 64 KiB)
layout(constant_id = 12) const uint HALF_WEIGHTS = 0;   // weights stored as fp16 (option)
layout(std140, binding = 1) uniform Weights { vec4 weights[WEIGHT_VECS]; };
// The same binding read as fp16: WEIGHT_VECS counts uvec4s of 8 halves then.
layout(std140, binding = 1) uniform WeightsHalf { uvec4 weights_h[WEIGHT_VECS]; };
#define SEMAP_HALF_WEIGHTS 1
layout(std430, binding = 2) readonly buffer Bias { vec4 bias[]; };
layout(std430, binding = 3) readonly buffer Residual { float residual[]; };
layout(std430, binding = 4) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvBlockParams q; };
#define p q.conv

#define OUTPUT_BLOCK q.block
#define WEIGHT_BASE 0u
#include "cnn/conv2d_body.glsl"


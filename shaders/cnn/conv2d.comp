#version 450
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
float act_load(uint i) { return act_in[i]; }
vec4 act_load4(uint i) { return act_in4[i]; }
layout(std430, binding = 1) readonly buffer Weights { vec4 weights[]; };
#define WEIGHT(i) weights[i]
layout(std430, binding = 2) readonly buffer Bias { vec4 bias[]; };
layout(std430, binding = 3) readonly buffer Residual { float residual[]; };
layout(std430, binding = 4) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { ConvParams p; };

#define OUTPUT_BLOCK gl_GlobalInvocationID.y
#define WEIGHT_BASE (ob * p.in_c * K * K * OCV)
#include "cnn/conv2d_body.glsl"


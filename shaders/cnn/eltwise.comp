#version 450
// Element-wise residual / skip add and ReLU: out = a + b or out = a, then optionally max(., 0).
// Used where an Add or Relu could not be fused into the convolution that produces its input.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
layout(push_constant) uniform Push { EltwiseParams p; };
#ifdef TEXELS
// cnn/eltwise_texels: a and b through RGBA32F texel views (llvmpipe gathers texel fetches where
// a storage-buffer load is a loop over the SIMD lanes), four values per step, written as vec4s;
// the host runs it where count is a multiple of 4 and the views are 16-byte aligned.
layout(binding = 0) uniform samplerBuffer a4;
layout(binding = 1) uniform samplerBuffer b4;
layout(std430, binding = 2) writeonly buffer ActOut { vec4 act_out4[]; };

void main() {
  const uint stride = gl_WorkGroupSize.x * gl_NumWorkGroups.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count / 4u; i += stride) {
    vec4 v = texelFetch(a4, int(i));
    if (p.add != 0u) v += texelFetch(b4, int(i));
    if (p.relu != 0u) v = max(v, vec4(0.0f));
    act_out4[i] = v;
  }
}
#else
layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(std430, binding = 2) writeonly buffer ActOut { float act_out[]; };

void main() {
  const uint stride = gl_WorkGroupSize.x * gl_NumWorkGroups.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float v = a[i];
    if (p.add != 0u) v += b[i];
    if (p.relu != 0u) v = max(v, 0.0f);
    act_out[i] = v;
  }
}
#endif

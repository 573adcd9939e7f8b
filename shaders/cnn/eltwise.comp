#version 450
// Element-wise residual / skip add and ReLU: out = a + b or out = a, then optionally max(., 0).
// Used where an Add or Relu could not be fused into the convolution that produces its input.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer A { float a[]; };
layout(std430, binding = 1) readonly buffer B { float b[]; };
layout(std430, binding = 2) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { EltwiseParams p; };

void main() {
  const uint stride = gl_WorkGroupSize.x * gl_NumWorkGroups.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) {
    float v = a[i];
    if (p.add != 0u) v += b[i];
    if (p.relu != 0u) v = max(v, 0.0f);
    act_out[i] = v;
  }
}

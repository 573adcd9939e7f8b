#version 450
// Copies uvec4 words: the compute-shader peer of vkCmdCopyBuffer in the bandwidth benchmark,
// and the smallest real kernel for measuring dispatch overhead.
layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Src { uvec4 src[]; };
layout(std430, binding = 1) writeonly buffer Dst { uvec4 dst[]; };
layout(push_constant) uniform Push { uint count; } p;

void main() {
  const uint stride = gl_WorkGroupSize.x * gl_NumWorkGroups.x;
  for (uint i = gl_GlobalInvocationID.x; i < p.count; i += stride) dst[i] = src[i];
}

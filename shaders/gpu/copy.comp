#version 450
// Copies uvec4 words: the compute-shader peer of vkCmdCopyBuffer in the bandwidth benchmark,
// and the smallest real kernel for measuring dispatch overhead. One word per invocation over
// a 2-D grid of groups (rows of gl_NumWorkGroups.x groups): on lavapipe a grid-stride loop
// here ran 3× slower than this flat form.
layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer Src { uvec4 src[]; };
layout(std430, binding = 1) writeonly buffer Dst { uvec4 dst[]; };
layout(push_constant) uniform Push { uint count; } p;

void main() {
  const uint i = gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x + gl_GlobalInvocationID.x;
  if (i < p.count) dst[i] = src[i];
}

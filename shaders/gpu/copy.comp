#version 450
// Copies uvec4 words: the compute-shader peer of vkCmdCopyBuffer in the bandwidth benchmark,
// and the smallest real kernel for measuring dispatch overhead. One word per invocation over
// a 2-D grid of groups (rows of gl_NumWorkGroups.x groups): on lavapipe a grid-stride loop
// here ran 3× slower than this flat form.
layout(local_size_x_id = 0) in;
#ifdef TEXELS
// gpu/copy_texels: the source through a uniform texel buffer (an RGBA32UI view), the path that
// gathers on llvmpipe where a storage-buffer load loops over the SIMD lanes.
layout(binding = 0) uniform usamplerBuffer src_texels;
#else
layout(std430, binding = 0) readonly buffer Src { uvec4 src[]; };
#endif
layout(std430, binding = 1) writeonly buffer Dst { uvec4 dst[]; };
layout(push_constant) uniform Push { uint count; } p;

void main() {
  const uint i = gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x + gl_GlobalInvocationID.x;
#ifdef TEXELS
  if (i < p.count) dst[i] = texelFetch(src_texels, int(i));
#else
  if (i < p.count) dst[i] = src[i];
#endif
}

#version 450
// benchmarks/gpu/texel_gather_probe: 8 gathered vec4 loads per invocation from the same data,
// through a storage buffer (mode 0) or a uniform texel buffer (mode 1), to measure what each
// costs on the device. See texel_gather_probe.cpp.
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
layout(std430, binding = 1) readonly buffer Idx { uint idx[]; };
layout(std430, binding = 2) writeonly buffer Dst { vec4 dst[]; };
layout(binding = 3) uniform samplerBuffer tsrc;
layout(push_constant) uniform P { uint n; uint mode; } p;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= p.n) return;
  uint j = idx[i];
  vec4 a = vec4(0);
  if (p.mode == 0u) { for (int k = 0; k < 8; ++k) a += src[(j + uint(k) * 977u) % p.n]; }
  else { for (int k = 0; k < 8; ++k) a += texelFetch(tsrc, int((j + uint(k) * 977u) % p.n)); }
  dst[i] = a;
}

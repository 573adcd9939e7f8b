// The activation input of a cnn kernel, read as act_load(i) (float i of the tensor) and, where
// the including shader defines ACT_IN4, act_load4(i) (vec4 i). With TEXELS defined (the
// cnn/*_texels variants, shaders/variants.cmake) binding ACT_IN is a uniform texel buffer (an
// R32F view of the tensor) and ACT_IN4 another (an RGBA32F view of the same bytes): llvmpipe
// gathers texel fetches across the SIMD lanes, where a storage-buffer load is a loop over the
// lanes with a branch per lane (benchmarks/gpu/texel_gather_probe). Without TEXELS both are
// storage buffers of the same tensor: the variant for ranges over maxTexelBufferElements. The
// host binds the views (engine/cnn layer_support: read_floats, read_vec4s).
#ifndef SEMAP_CNN_ACT_IN_GLSL
#define SEMAP_CNN_ACT_IN_GLSL
#ifdef TEXELS
layout(binding = ACT_IN) uniform samplerBuffer act_in_texels;
float act_load(uint i) { return texelFetch(act_in_texels, int(i)).x; }
#ifdef ACT_IN4
layout(binding = ACT_IN4) uniform samplerBuffer act_in4_texels;
vec4 act_load4(uint i) { return texelFetch(act_in4_texels, int(i)); }
#endif
#else
layout(std430, binding = ACT_IN) readonly buffer ActIn { float act_in[]; };
float act_load(uint i) { return act_in[i]; }
#ifdef ACT_IN4
layout(std430, binding = ACT_IN4) readonly buffer ActIn4 { vec4 act_in4[]; };
vec4 act_load4(uint i) { return act_in4[i]; }
#endif
#endif
#endif

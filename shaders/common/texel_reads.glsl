// Input maps read through uniform texel buffers (built with TEXELS defined: the NAME_texels
// variant of a kernel, shaders/variants.cmake) or through readonly storage buffers (the plain
// kernel): the same source, the same words read, the same results. On llvmpipe a texelFetch
// gathers where a storage-buffer load loops over the SIMD lanes; Vulkan guarantees only 65,536
// texels per view, so the host picks the storage variant for larger maps
// (engine/slam/texel_reads.hpp). Shader-only (no host counterpart).
//   INPUT_VEC4(binding, Block, name)   vec4 maps (RGBA32F views)
//   INPUT_FLOAT(binding, Block, name)  float maps (R32F views)
//   INPUT_UINT(binding, Block, name)   uint words (R32UI views)
//   LOAD4(name, i), LOAD1(name, i)     element i of a vec4 map, of a float or uint map
#ifndef SEMAP_COMMON_TEXEL_READS_GLSL
#define SEMAP_COMMON_TEXEL_READS_GLSL

#ifdef TEXELS
#define INPUT_VEC4(b, Block, name) layout(binding = b) uniform samplerBuffer name
#define INPUT_FLOAT(b, Block, name) layout(binding = b) uniform samplerBuffer name
#define INPUT_UINT(b, Block, name) layout(binding = b) uniform usamplerBuffer name
#define LOAD4(name, i) texelFetch(name, int(i))
#define LOAD1(name, i) texelFetch(name, int(i)).x
#else
#define INPUT_VEC4(b, Block, name) layout(std430, binding = b) readonly buffer Block { vec4 name[]; }
#define INPUT_FLOAT(b, Block, name) layout(std430, binding = b) readonly buffer Block { float name[]; }
#define INPUT_UINT(b, Block, name) layout(std430, binding = b) readonly buffer Block { uint name[]; }
#define LOAD4(name, i) name[i]
#define LOAD1(name, i) name[i]
#endif

#endif

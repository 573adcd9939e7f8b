// Prelude of every header shared between GLSL and C++ ("one per-pixel function, two callers").
// In a shader it is plain GLSL 450. On the host, engine/gpu/shader_math.hpp includes GLM and
// defines SEMAP_HOST before including the shared headers inside namespace semap::shader, so
// the same function bodies compile as C++. Shared code therefore keeps to the common subset:
// no in/out/inout parameters, float literals with an f suffix, no GLSL-only built-ins.
#ifndef SEMAP_COMMON_SHARED_GLSL
#define SEMAP_COMMON_SHARED_GLSL

#ifdef SEMAP_HOST
#define SEMAP_FN inline
#else
#define SEMAP_FN
#endif

#endif

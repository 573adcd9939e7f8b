// The host side of the GLSL/C++ shared headers (shaders/common/*.glsl): GLM supplies the GLSL
// types and functions, and the shared headers are included inside namespace semap::shader.
// Include this first, then the shared header, from a stage's .hpp:
//   #include "gpu/shader_math.hpp"
//   namespace semap::shader {
//   #include "common/depth.glsl"
//   }
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cstddef>

#define SEMAP_HOST 1

namespace semap::shader {
using namespace glm;
// Prefer GLM's overloads to the C library's int versions for unqualified calls.
using glm::abs;
using glm::clamp;
using glm::max;
using glm::min;
using glm::sqrt;
using glm::floor;
using glm::exp;
using uint = glm::uint;
}  // namespace semap::shader

// std430 mirrors: size and offset checks for structs shared with shaders.
#define SEMAP_STD430_SIZE(type, bytes) static_assert(sizeof(type) == (bytes), #type " size differs from its GLSL std430 layout")
#define SEMAP_STD430_OFFSET(type, member, bytes) \
  static_assert(offsetof(type, member) == (bytes), #type "::" #member " offset differs from GLSL std430")

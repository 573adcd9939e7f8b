// Push constants of the preprocessing kernels, declared once for GLSL and C++ (std430 rules:
// vec4 members first so both sides agree without padding; the host static_asserts offsets).
#ifndef SEMAP_COMMON_PREPROCESS_PARAMS_GLSL
#define SEMAP_COMMON_PREPROCESS_PARAMS_GLSL
#include "common/shared.glsl"

struct DepthMetricParams {
  uint width;
  uint height;
  uint raw_u16;      // 1: input is packed uint16 sensor values, 0: float metres
  uint invalid_raw;  // second no-measurement raw code, 0 if none
  float scale;       // raw units per metre
  float min_m;
  float max_m;
  uint pad0;
};

struct ImageParams {  // vertex_map, normal_map
  vec4 intrinsics;    // fx, fy, cx, cy
  uint width;
  uint height;
  uint pad0;
  uint pad1;
};

struct PyramidParams {
  uint in_width;
  uint in_height;
  uint out_width;
  uint out_height;
  float max_diff;
  uint pad0;
  uint pad1;
  uint pad2;
};

#endif

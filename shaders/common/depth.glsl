// Depth conversion, shared by slam/depth_metric and its CPU reference.
#ifndef SEMAP_COMMON_DEPTH_GLSL
#define SEMAP_COMMON_DEPTH_GLSL
#include "common/shared.glsl"

// Metric depth with everything unusable mapped to 0 ("invalid"): out of [min_m, max_m],
// zero, negative, infinite and NaN (every comparison with NaN is false, so it fails the test).
SEMAP_FN float metric_depth(float d, float min_m, float max_m) {
  return (d >= min_m && d <= max_m) ? d : 0.0f;
}

// A raw sensor value (uint16, 0 = no measurement) in metres: raw / scale (TUM 5000, 7-Scenes 1000).
// `invalid_raw` is a second no-measurement code (65535 on some sensors; 0 disables it).
SEMAP_FN float depth_from_raw(uint raw, uint invalid_raw, float scale, float min_m, float max_m) {
  if (raw == 0u || (invalid_raw != 0u && raw == invalid_raw)) return 0.0f;
  return metric_depth(float(raw) / scale, min_m, max_m);
}

#endif

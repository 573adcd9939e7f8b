// Depth conversion and the 2× pyramid rule, shared by slam/depth_metric, slam/depth_pyramid
// and their CPU references.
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

// One pixel of the next pyramid level from its 2×2 block (d00 is the block's top-left pixel,
// the one at the same scaled position): the mean of the valid block pixels within max_diff of
// d00, so a block straddling a depth edge does not blend foreground and background; invalid
// when d00 is.
SEMAP_FN float pyramid_depth(float d00, float d10, float d01, float d11, float max_diff) {
  if (d00 <= 0.0f) return 0.0f;
  float sum = d00;
  float n = 1.0f;
  if (d10 > 0.0f && abs(d10 - d00) <= max_diff) { sum += d10; n += 1.0f; }
  if (d01 > 0.0f && abs(d01 - d00) <= max_diff) { sum += d01; n += 1.0f; }
  if (d11 > 0.0f && abs(d11 - d00) <= max_diff) { sum += d11; n += 1.0f; }
  return sum / n;
}

#endif

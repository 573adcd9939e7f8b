// Per-pixel math of the bilateral depth filter and the intensity image (DESIGN.md
// "Preprocessing"; the photometric term of "Tracking"), shared by the kernels and their
// CPU references.
#ifndef SEMAP_COMMON_FILTER_GLSL
#define SEMAP_COMMON_FILTER_GLSL
#include "common/shared.glsl"

// Weight of neighbour (dx, dy) with depth dn for a centre of depth dc: spatial Gaussian times
// range Gaussian; 0 for invalid neighbours and for those across a depth edge (|dn - dc| > max_diff).
SEMAP_FN float bilateral_weight(int dx, int dy, float dc, float dn, float inv_2ss, float inv_2sd, float max_diff) {
  if (dn <= 0.0f) return 0.0f;
  const float dd = dn - dc;
  if (abs(dd) > max_diff) return 0.0f;
  return exp(-float(dx * dx + dy * dy) * inv_2ss - dd * dd * inv_2sd);
}

// Luma in [0, 1] of an RGBA8 word (r in the low byte), Rec. 601 weights.
SEMAP_FN float intensity_of(uint rgba) {
  const float r = float(rgba & 0xFFu);
  const float g = float((rgba >> 8u) & 0xFFu);
  const float b = float((rgba >> 16u) & 0xFFu);
  return (0.299f * r + 0.587f * g + 0.114f * b) / 255.0f;
}

// Intensity gradient by the Sobel operator (divided by 8: intensity per pixel), from the 3×3
// neighbourhood in row order (a = top-left ... i = bottom-right). Negative intensities mark
// pixels without data; the gradient is then invalid (w = 0). Result: (I, dI/dx, dI/dy, valid).
SEMAP_FN vec4 sobel_gradient(float a, float b, float c, float d, float e, float f, float g, float h, float i) {
  if (a < 0.0f || b < 0.0f || c < 0.0f || d < 0.0f || e < 0.0f || f < 0.0f || g < 0.0f || h < 0.0f || i < 0.0f)
    return vec4(e, 0.0f, 0.0f, 0.0f);
  const float gx = ((c + 2.0f * f + i) - (a + 2.0f * d + g)) * 0.125f;
  const float gy = ((g + 2.0f * h + i) - (a + 2.0f * b + c)) * 0.125f;
  return vec4(e, gx, gy, 1.0f);
}

#endif

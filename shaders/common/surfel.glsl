// The surfel and its update rules (DESIGN.md "Surfel fusion"; Keller et al. 2013, §4), shared by
// the fusion kernels and their CPU references. std430, four vec4-sized fields (64 bytes); the host
// mirror and its layout checks are in engine/slam/slam_params.hpp.
#ifndef SEMAP_COMMON_SURFEL_GLSL
#define SEMAP_COMMON_SURFEL_GLSL
#include "common/shared.glsl"

struct Surfel {
  vec4 pos_conf;        // world position, confidence
  vec4 normal_radius;   // world unit normal, radius (metres)
  vec4 color_time;      // rgb in [0, 1], frame last updated
  uvec4 label_created;  // segment label (0: none; reserved for segmentation), frame created, 2 spare
};

// A surfel from its first rows, as the splats and the fusion's search read it (position and
// normal, and colour where it draws one); the label row left empty.
SEMAP_FN Surfel surfel_rows(vec4 pos_conf, vec4 normal_radius, vec4 color_time) {
  return Surfel(pos_conf, normal_radius, color_time, uvec4(0u));
}

// Confidence increment α = exp(-γ² / 2σ²), γ the pixel's distance from the image centre
// normalised by the half diagonal (Keller et al. eq. 1; DESIGN.md σ = 0.6).
SEMAP_FN float surfel_alpha(float x, float y, float width, float height, float sigma) {
  const float cx = 0.5f * (width - 1.0f);
  const float cy = 0.5f * (height - 1.0f);
  const float dx = x - cx;
  const float dy = y - cy;
  const float gamma2 = (dx * dx + dy * dy) / (cx * cx + cy * cy);
  return exp(-gamma2 / (2.0f * sigma * sigma));
}

// Radius of the disc a pixel covers at depth d: r = √2·d / (f·|n_z|), n in camera coordinates;
// grazing views are capped at |n_z| = 0.25 so one pixel never makes a huge surfel.
SEMAP_FN float surfel_radius(float d, float f, float nz) {
  return 1.41421356f * d / (f * max(abs(nz), 0.25f));
}

// A new surfel from one measurement.
SEMAP_FN Surfel surfel_new(vec3 p, vec3 n, vec3 rgb, float radius, float alpha, float frame) {
  return Surfel(vec4(p, alpha), vec4(n, radius), vec4(rgb, frame), uvec4(0u, uint(frame), 0u, 0u));
}

// Confidence-weighted merge of a measurement into a surfel (Keller et al. eq. 2): position,
// normal, colour and radius move towards the measurement by α / (c + α); confidence += α. A
// measurement coarser than coarsen_ratio × the surfel's radius only adds confidence and marks
// the surfel seen, so a distant view never blurs detail seen from close up.
SEMAP_FN Surfel surfel_merge(Surfel s, vec3 p, vec3 n, vec3 rgb, float radius, float alpha, float frame,
                             float coarsen_ratio) {
  const float c = s.pos_conf.w;
  const float c_new = c + alpha;
  Surfel o = s;
  o.pos_conf.w = c_new;
  o.color_time.w = frame;
  if (radius > coarsen_ratio * s.normal_radius.w) return o;
  const float a = alpha / c_new;
  const float b = c / c_new;
  o.pos_conf = vec4(b * vec3(s.pos_conf) + a * p, c_new);
  vec3 nm = b * vec3(s.normal_radius) + a * n;
  const float len = length(nm);
  nm = len > 1e-6f ? nm / len : vec3(s.normal_radius);
  o.normal_radius = vec4(nm, b * s.normal_radius.w + a * radius);
  o.color_time = vec4(b * vec3(s.color_time) + a * rgb, frame);
  return o;
}

// Whether surfel s (world) can absorb the measurement p, n seen along the ray from cam:
// along-ray distance within max_diff and normals within the angle whose cosine is min_cos.
SEMAP_FN bool surfel_compatible(Surfel s, vec3 p, vec3 n, vec3 cam, float max_diff, float min_cos) {
  const vec3 ray = normalize(p - cam);
  const float along = dot(vec3(s.pos_conf) - p, ray);
  return abs(along) <= max_diff && dot(vec3(s.normal_radius), n) >= min_cos;
}

// Squared distance of the surfel from the viewing ray through p (the tie-break among candidates).
SEMAP_FN float surfel_ray_distance2(Surfel s, vec3 p, vec3 cam) {
  const vec3 ray = normalize(p - cam);
  const vec3 d = vec3(s.pos_conf) - cam;
  const vec3 perp = d - dot(d, ray) * ray;
  return dot(perp, perp);
}

// Stale unstable surfels are removed (DESIGN.md: unstable and unseen for t_max frames).
SEMAP_FN bool surfel_keep(Surfel s, float frame, float stable_conf, float max_unseen) {
  return s.pos_conf.w >= stable_conf || frame - s.color_time.w <= max_unseen;
}

#endif

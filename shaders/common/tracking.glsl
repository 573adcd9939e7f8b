// Per-pixel terms of the frame-to-model tracker (DESIGN.md "Tracking"): projective data
// association, the point-to-plane ICP row, the photometric row and the robust weight. The
// twist ξ = (t, ω) acts on the left in the model camera frame: p' = p + t + ω × p.
#ifndef SEMAP_COMMON_TRACKING_GLSL
#define SEMAP_COMMON_TRACKING_GLSL
#include "common/shared.glsl"

// One linearised residual: r + J·ξ with J = (jt, jr); valid = 0 when the pixel contributes nothing.
struct JacobianRow {
  vec3 jt;
  vec3 jr;
  float r;
  float valid;
};

// Projective association: p (frame point in the model camera) and its normal np against the
// model point vm and normal nm found at p's projection (Newcombe et al. 2011, eq. 16-17).
SEMAP_FN bool icp_compatible(vec3 p, vec3 np, vec3 vm, vec3 nm, float max_dist, float min_normal_cos) {
  const vec3 d = p - vm;
  return dot(d, d) <= max_dist * max_dist && dot(np, nm) >= min_normal_cos;
}

// The association distance for a point at depth z: max_dist up to ref_depth, growing with z²
// beyond it (the axial noise of a structured-light sensor grows with z²); ref_depth <= 0: max_dist.
SEMAP_FN float association_distance(float max_dist, float z, float ref_depth) {
  if (ref_depth <= 0.0f) return max_dist;
  const float s = max(1.0f, z / ref_depth);
  return max_dist * s * s;
}

// Point-to-plane residual r = n_m · (p - v_m) and its derivative with respect to ξ
// (Low 2004: ∂r/∂t = n_m, ∂r/∂ω = p × n_m).
SEMAP_FN JacobianRow icp_row(vec3 p, vec3 vm, vec3 nm) {
  return JacobianRow(nm, cross(p, nm), dot(nm, p - vm), 1.0f);
}

// Photometric residual r = I_frame(u) - I_model(π(p)) with the model's intensity and gradient
// g = (I, dI/dx, dI/dy) at π(p); ∂r/∂p = -∇_p I_model = -(gx fx / z, gy fy / z, -(gx fx x + gy fy y) / z²).
SEMAP_FN JacobianRow photometric_row(vec3 p, vec4 k, float i_frame, vec3 g) {
  const float iz = 1.0f / p.z;
  const float ax = g.y * k.x * iz;
  const float ay = g.z * k.y * iz;
  const vec3 grad = vec3(ax, ay, -(ax * p.x + ay * p.y) * iz);
  return JacobianRow(-grad, -cross(p, grad), i_frame - g.x, 1.0f);
}

// Rolling shutter (issue 14, round seven): a frame point p measured `d` readouts after the time
// the frame's pose refers to, by a camera moving with the twist (v, ω) per readout (its own
// camera frame), lies at p + d (ω × p + v) in the camera at that time (first order); a normal n
// turns to n + d ω × n. d = (row fraction - reference), the reference being where in the readout
// the pose's time falls (0: first row, 0.5: the middle, 1: last).
SEMAP_FN vec3 rolling_shutter_point(vec3 p, float d, vec3 w, vec3 v) {
  return p + d * (cross(w, p) + v);
}
SEMAP_FN vec3 rolling_shutter_normal(vec3 n, float d, vec3 w) {
  return n + d * cross(w, n);
}
// The row fraction's offset from the reference for pixel row y of a height-row image (the row's
// centre).
SEMAP_FN float rolling_shutter_offset(uint y, uint height, float reference) {
  return (float(y) + 0.5f) / float(height) - reference;
}

// Huber weight for iteratively reweighted least squares: 1 inside ±k, k/|r| outside.
SEMAP_FN float huber_weight(float r, float k) {
  const float a = abs(r);
  return a <= k ? 1.0f : k / a;
}

// Student-t weight (Kerl et al. 2013, DVO) of a residual with scale σ and ν degrees of freedom,
// normalised to 1 at r = 0 so that it trades against the other term as the Huber weight does:
// ν / (ν + (r/σ)²). The t distribution's scale is then the fixed point of
// σ² = (ν + 1)/ν · Σ w r² / n (w at the previous σ), which the host iterates from the reduction's sums.
SEMAP_FN float student_t_weight(float r, float scale, float nu) {
  const float x = r / scale;
  return nu / (nu + x * x);
}

// The robust weight of a residual: Student-t with ν = nu > 0 and scale `scale`, else Huber with
// threshold `scale`.
SEMAP_FN float robust_weight(float r, float scale, float nu) {
  return nu > 0.0f ? student_t_weight(r, scale, nu) : huber_weight(r, scale);
}

// Weight of a correspondence with a model surfel of confidence conf (≈ its observations): 1 from
// `full` up, conf / full below it; full <= 0 weighs every surfel alike. Lets the tracking model
// draw surfels seen once without their pulling the solve as much as confirmed ones.
SEMAP_FN float confidence_weight(float conf, float full) {
  return full > 0.0f ? min(1.0f, conf / full) : 1.0f;
}

#endif

#version 450
// One Gauss-Newton iteration of frame-to-model tracking at one pyramid level: per frame pixel,
// projective association with the rendered model, the point-to-plane row and (with λ > 0) the
// photometric row (common/tracking.glsl), each with its robust weight (Huber, or Student-t: IcpParams
// robust) and, with CONF_FULL > 0, weighted by the model surfel's confidence; summed per workgroup
// into 31 floats: the upper triangle of JᵀWJ (21), JᵀWr (6), Σ w r² of the ICP term and the inlier
// count, Σ w r² of the photometric term and its count (w the robust weight alone: the scales'
// fixed-point updates on the host).
// Each subgroup sums its lanes with subgroupAdd (any subgroup size: lavapipe 4, 8 or 16, GPUs 32
// or 64) into one row of partials; the last subgroup to finish (an atomic count of finished
// subgroups) sums all rows into `sums` and resets the count for the next dispatch: one dispatch
// per Gauss-Newton iteration, and no workgroup barrier (on lavapipe a barrier() compiles the
// whole shader as coroutines whose locals, acc[] here, live in memory: 4x slower).
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_EXT_control_flow_attributes : require
#include "common/camera.glsl"
#include "common/slam_params.glsl"
#include "common/texel_reads.glsl"
#include "common/tracking.glsl"

#define ROW 31

layout(local_size_x_id = 0) in;
// Model confidence at which a correspondence has full weight (common/tracking.glsl
// confidence_weight; 0: every drawn surfel weighs alike).
// The photometric residuals' Huber threshold (or Student-t scale) where IcpParams robust.y is 0.
layout(constant_id = 3) const float PHOTO_HUBER = 0.1f;
layout(constant_id = 4) const float CONF_FULL = 0.0f;
// Depth beyond which the association distance grows with z² (common/tracking.glsl
// association_distance; 0: p.max_dist at every depth).
layout(constant_id = 5) const float DIST_REF_DEPTH = 0.0f;
// ROLLING_SHUTTER defined (the slam/icp_reduce_rs builds, shaders/variants.cmake): each frame
// point is corrected for its row's time with the camera's motion in `motion` (common/tracking.glsl
// rolling_shutter_point); without it (a global shutter) the kernel has none of that code.

// The maps, through texel buffers in slam/icp_reduce_texels (common/texel_reads.glsl; chosen by
// engine/slam/icp_reduce.cpp while every map fits the device's maxTexelBufferElements), through
// storage buffers here.
INPUT_VEC4(0, FrameVertices, frame_vertices);
INPUT_VEC4(1, FrameNormals, frame_normals);
INPUT_FLOAT(2, FrameIntensity, frame_intensity);
INPUT_VEC4(3, ModelVertices, model_vertices);
INPUT_VEC4(4, ModelNormals, model_normals);
INPUT_VEC4(5, ModelGradient, model_gradient);
INPUT_VEC4(9, ModelColors, model_colors);  // w = confidence
layout(std430, binding = 6) coherent buffer Partials { float partials[]; };
layout(std430, binding = 7) writeonly buffer Sums { float sums[]; };
layout(std430, binding = 8) coherent buffer Done { uint rows_done; };
layout(push_constant) uniform Push { IcpParams p; };
#ifdef ROLLING_SHUTTER
// The camera's motion over one readout (IcpMotion in common/slam_params.glsl; written by the host
// per iteration: the push constants are full).
layout(std430, binding = 10) readonly buffer Motion { IcpMotion motion; };
#endif


float acc[ROW];

// acc += w·(JᵀJ upper triangle, Jᵀr) with every index a constant, so the accumulators stay in
// registers: written as the loop nest over the upper triangle, the index stayed dynamic after
// lavapipe's compiler unrolled what it could, and acc[] went to memory. The products are the
// loop's, (w·j_a)·j_b, in the same order.
void add_row(JacobianRow row, float w) {
  const float j0 = row.jt.x, j1 = row.jt.y, j2 = row.jt.z, j3 = row.jr.x, j4 = row.jr.y, j5 = row.jr.z;
  const float w0 = w * j0, w1 = w * j1, w2 = w * j2, w3 = w * j3, w4 = w * j4, w5 = w * j5;
  acc[0] += w0 * j0; acc[1] += w0 * j1; acc[2] += w0 * j2; acc[3] += w0 * j3; acc[4] += w0 * j4; acc[5] += w0 * j5;
  acc[6] += w1 * j1; acc[7] += w1 * j2; acc[8] += w1 * j3; acc[9] += w1 * j4; acc[10] += w1 * j5;
  acc[11] += w2 * j2; acc[12] += w2 * j3; acc[13] += w2 * j4; acc[14] += w2 * j5;
  acc[15] += w3 * j3; acc[16] += w3 * j4; acc[17] += w3 * j5;
  acc[18] += w4 * j4; acc[19] += w4 * j5;
  acc[20] += w5 * j5;
  acc[21] += w0 * row.r; acc[22] += w1 * row.r; acc[23] += w2 * row.r;
  acc[24] += w3 * row.r; acc[25] += w4 * row.r; acc[26] += w5 * row.r;
}

// Bilinear sample of the model gradient map; valid only where all four texels are.
vec4 sample_gradient(vec2 uv) {
  const ivec2 i0 = ivec2(floor(uv));
  if (i0.x < 0 || i0.y < 0 || i0.x + 1 >= int(p.model_width) || i0.y + 1 >= int(p.model_height)) return vec4(0.0f);
  const vec2 f = uv - vec2(i0);
  const uint base = uint(i0.y) * p.model_width + uint(i0.x);
  const vec4 g00 = LOAD4(model_gradient, base);
  const vec4 g10 = LOAD4(model_gradient, base + 1u);
  const vec4 g01 = LOAD4(model_gradient, base + p.model_width);
  const vec4 g11 = LOAD4(model_gradient, base + p.model_width + 1u);
  if (g00.w == 0.0f || g10.w == 0.0f || g01.w == 0.0f || g11.w == 0.0f) return vec4(0.0f);
  return mix(mix(g00, g10, f.x), mix(g01, g11, f.x), f.y);
}

void accumulate(uint i) {
  const vec4 v = LOAD4(frame_vertices, i);
  const vec4 n = LOAD4(frame_normals, i);
  if (v.w == 0.0f || n.w == 0.0f) return;
#ifdef ROLLING_SHUTTER
  const float d = rolling_shutter_offset(i / p.width, p.height, motion.omega.w);
  const vec3 vf = rolling_shutter_point(v.xyz, d, motion.omega.xyz, motion.velocity.xyz);
  const vec3 nf = rolling_shutter_normal(n.xyz, d, motion.omega.xyz);
#else
  const vec3 vf = v.xyz, nf = n.xyz;
#endif
  const vec3 q = vec3(p.frame_to_model * vec4(vf, 1.0f));
  if (q.z <= 0.0f) return;
  const vec3 nq = mat3(p.frame_to_model) * nf;
  const vec2 uv = project(p.model_intrinsics, q);
  const ivec2 px = ivec2(floor(uv + 0.5f));
  if (px.x < 0 || px.y < 0 || px.x >= int(p.model_width) || px.y >= int(p.model_height)) return;
  const uint j = uint(px.y) * p.model_width + uint(px.x);
  const vec4 vm = LOAD4(model_vertices, j);
  const vec4 nm = LOAD4(model_normals, j);
  if (vm.w == 0.0f || nm.w == 0.0f) return;
  if (!icp_compatible(q, nq, vm.xyz, nm.xyz, association_distance(p.max_dist, q.z, DIST_REF_DEPTH), p.min_normal_cos))
    return;
  const JacobianRow row = icp_row(q, vm.xyz, nm.xyz);
  const float w = robust_weight(row.r, p.huber, p.robust.x);
  const float cw = CONF_FULL > 0.0f ? confidence_weight(LOAD4(model_colors, j).w, CONF_FULL) : 1.0f;
  add_row(row, cw * w);
  acc[27] += w * row.r * row.r;
  acc[28] += 1.0f;
  if (p.rgb_weight > 0.0f) {
    const vec4 g = sample_gradient(uv);
    if (g.w > 0.999f) {
      const JacobianRow pr = photometric_row(q, p.model_intrinsics, LOAD1(frame_intensity, i), g.xyz);
      const float wp = robust_weight(pr.r, p.robust.y > 0.0f ? p.robust.y : PHOTO_HUBER, p.robust.z);
      add_row(pr, cw * p.rgb_weight * wp);
      acc[29] += wp * pr.r * pr.r;
      acc[30] += 1.0f;
    }
  }
}

void main() {
  [[unroll]] for (uint k = 0u; k < ROW; ++k) acc[k] = 0.0f;
  const uint pixels = p.width * p.height;
  for (uint i = gl_GlobalInvocationID.x; i < pixels; i += gl_WorkGroupSize.x * gl_NumWorkGroups.x) accumulate(i);
  const uint row = gl_WorkGroupID.x * gl_NumSubgroups + gl_SubgroupID;
  [[unroll]] for (uint k = 0u; k < ROW; ++k) {
    const float sum = subgroupAdd(acc[k]);
    if (subgroupElect()) partials[row * ROW + k] = sum;
  }
  // This row is visible to every subgroup before it counts as done.
  memoryBarrierBuffer();
  uint done = 0u;
  if (subgroupElect()) done = atomicAdd(rows_done, 1u) + 1u;
  done = subgroupMax(done);  // the elected lane's count, for every lane
  const uint rows = gl_NumWorkGroups.x * gl_NumSubgroups;
  if (done != rows) return;
  memoryBarrierBuffer();
  for (uint k = gl_SubgroupInvocationID; k < ROW; k += gl_SubgroupSize) {
    float sum = 0.0f;
    for (uint r = 0u; r < rows; ++r) sum += partials[r * ROW + k];
    sums[k] = sum;
  }
  if (subgroupElect()) rows_done = 0u;  // ready for the next dispatch
}

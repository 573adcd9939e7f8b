#version 450
// Sums of fixed-length float vectors: rows[M][K] -> sums[groups][K], one partial sum per
// workgroup. Run twice (the second time over the partials with one group) for a total.
// The building block of every reduction in semap (ICP normal equations, statistics).
//
// Layout for SIMD devices (lavapipe runs 8 lanes per subgroup on the CPU): the workgroup
// covers R = WG / K whole rows at a time, lane l summing component l % K of row l / K, so
// neighbouring lanes read neighbouring floats. One barrier, then K lanes fold the R partials.
layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint K = 1;  // vector length, 1..WG

layout(std430, binding = 0) readonly buffer Rows { float rows[]; };
layout(std430, binding = 1) writeonly buffer Sums { float sums[]; };
layout(push_constant) uniform Push {
  uint row_count;
  uint row_stride;  // floats between consecutive rows (>= K)
  uint first_row;
  uint pad0;
} p;

shared float partial[gl_WorkGroupSize.x];

void main() {
  const uint lane = gl_LocalInvocationID.x;
  const uint R = gl_WorkGroupSize.x / K;  // rows per step of one workgroup
  const uint component = lane % K;
  const uint row_in_step = lane / K;
  float acc = 0.0f;
  if (row_in_step < R) {
    const uint step = R * gl_NumWorkGroups.x;
    for (uint r = gl_WorkGroupID.x * R + row_in_step; r < p.row_count; r += step)
      acc += rows[(p.first_row + r) * p.row_stride + component];
  }
  partial[lane] = acc;
  barrier();
  if (lane < K) {
    float sum = 0.0f;
    for (uint j = 0u; j < R; ++j) sum += partial[j * K + lane];
    sums[gl_WorkGroupID.x * K + lane] = sum;
  }
}

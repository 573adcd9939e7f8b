#version 450
// Sums of fixed-length float vectors: rows[M][K] -> sums[groups][K], one partial sum per
// workgroup. Run twice (the second time over the partials with one group) for a total.
// The building block of every reduction in semap (ICP normal equations, statistics).
// Workgroup size must be a power of two (the host checks).

layout(local_size_x_id = 0) in;
layout(constant_id = 3) const uint K = 1;  // vector length

layout(std430, binding = 0) readonly buffer Rows { float rows[]; };
layout(std430, binding = 1) writeonly buffer Sums { float sums[]; };
layout(push_constant) uniform Push {
  uint row_count;
  uint row_stride;  // floats between consecutive rows (>= K)
  uint first_row;
  uint pad0;
} p;

shared float partial[gl_WorkGroupSize.x * K];

void main() {
  const uint lane = gl_LocalInvocationID.x;
  const uint wg = gl_WorkGroupSize.x;
  const uint stride = wg * gl_NumWorkGroups.x;
  for (uint k = 0u; k < K; ++k) partial[lane * K + k] = 0.0f;
  // Grid-stride accumulation: each invocation sums every stride-th row.
  for (uint r = gl_GlobalInvocationID.x; r < p.row_count; r += stride) {
    const uint base = (p.first_row + r) * p.row_stride;
    for (uint k = 0u; k < K; ++k) partial[lane * K + k] += rows[base + k];
  }
  barrier();
  // Tree over the workgroup: pairwise sums keep float rounding error at O(log n).
  for (uint s = wg / 2u; s > 0u; s >>= 1u) {
    if (lane < s)
      for (uint k = 0u; k < K; ++k) partial[lane * K + k] += partial[(lane + s) * K + k];
    barrier();
  }
  if (lane < K) {
    for (uint k = lane; k < K; k += wg) sums[gl_WorkGroupID.x * K + k] = partial[k];
  }
}

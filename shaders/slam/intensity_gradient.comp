#version 450
// Intensity -> (I, dI/dx, dI/dy, valid) by Sobel (common/filter.glsl sobel_gradient); negative
// intensity marks pixels without data (rendered maps), the border is invalid.
#include "common/filter.glsl"
#include "common/slam_params.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
INPUT_FLOAT(0, IntensityIn, intensity_in);  // a texel buffer in slam/intensity_gradient_texels
layout(std430, binding = 1) writeonly buffer GradientOut { vec4 gradient_out[]; };
layout(push_constant) uniform Push { IntensityParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  const uint w = p.out_width;
  if (xy.x >= w || xy.y >= p.out_height) return;
  const uint i = xy.y * w + xy.x;
  if (xy.x == 0u || xy.y == 0u || xy.x + 1u >= w || xy.y + 1u >= p.out_height) {
    gradient_out[i] = vec4(LOAD1(intensity_in, i), 0.0f, 0.0f, 0.0f);
    return;
  }
  gradient_out[i] = sobel_gradient(LOAD1(intensity_in, i - w - 1u), LOAD1(intensity_in, i - w),
                                   LOAD1(intensity_in, i - w + 1u), LOAD1(intensity_in, i - 1u),
                                   LOAD1(intensity_in, i), LOAD1(intensity_in, i + 1u),
                                   LOAD1(intensity_in, i + w - 1u), LOAD1(intensity_in, i + w),
                                   LOAD1(intensity_in, i + w + 1u));
}

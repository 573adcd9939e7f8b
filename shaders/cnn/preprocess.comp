#version 450
// 8-bit interleaved RGB (OpenCV CV_8UC3 in RGB order, packed into 32-bit words) -> the
// network's normalised planar float input (common/cnn_params.glsl normalize_channel). Each
// invocation does 4 consecutive pixels of the image (row-major, across row ends): their 12
// bytes are exactly 3 words, loaded once. The words come from a storage buffer, or from a
// uniform texel buffer (an R32UI view) in cnn/preprocess_texels, which llvmpipe gathers where
// a storage-buffer load is a loop over the SIMD lanes.
#include "common/cnn_params.glsl"

layout(local_size_x_id = 0) in;
#ifdef TEXELS
layout(binding = 0) uniform usamplerBuffer rgb_texels;
uint rgb_word(uint i) { return texelFetch(rgb_texels, int(i)).x; }
#else
layout(std430, binding = 0) readonly buffer RgbIn { uint rgb_in[]; };
uint rgb_word(uint i) { return rgb_in[i]; }
#endif
layout(std430, binding = 1) writeonly buffer ActOut { float act_out[]; };
layout(push_constant) uniform Push { PlaneParams p; };

void main() {
  // Pixels 4q .. 4q + 3, over a 2-D grid of groups (rows of gl_NumWorkGroups.x groups).
  const uint q = gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x + gl_GlobalInvocationID.x;
  const uint plane = p.h * p.w;
  if (4u * q >= plane) return;
  // The buffer holds ceil(3·plane / 4) words; the last quad's words past it are not used.
  const uint last_word = (3u * plane + 3u) / 4u - 1u;
  uint words[3];
  for (uint k = 0u; k < 3u; ++k) words[k] = rgb_word(min(3u * q + k, last_word));
  for (uint x = 0u; x < 4u; ++x) {
    const uint i = 4u * q + x;
    if (i >= plane) break;
    for (uint c = 0u; c < 3u; ++c) {
      const uint b = 3u * x + c;  // byte of the quad: a constant after unrolling
      const uint value = (words[b / 4u] >> ((b % 4u) * 8u)) & 0xFFu;
      act_out[c * plane + i] = normalize_channel(value, p.mean[c], p.inv_std[c]);
    }
  }
}

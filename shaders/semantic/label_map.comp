#version 450
// The rendered segmentation map L (paper §III-D): each pixel's winning surfel (the index image
// of a map rendering at the current pose) gives its segment label, resolved through merges
// (resolve[l] = the label l now stands for); φ = NO_LABEL where no surfel or no label.
#include "common/label.glsl"
#include "common/fusion_params.glsl"
#include "common/surfel.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// Through texel views in semantic/label_map_texels (common/texel_reads.glsl); the surfels as
// rows of words (the label row read).
INPUT_UINT(0, IndexIn, index_in);
INPUT_UVEC4(1, SurfelRows, surfel_rows_in);
INPUT_UINT(2, Resolve, resolve);
layout(std430, binding = 3) writeonly buffer LabelOut { uint label_out[]; };
layout(push_constant) uniform Push { LabelRenderParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const uint s = LOAD1(index_in, i);
  uint label = SEMAP_NO_LABEL;
  if (s != 0xFFFFFFFFu) {
    const uint l = surfel_label_decode(LOAD4(surfel_rows_in, s * 4u + 3u).x);
    if (l < p.label_capacity) label = LOAD1(resolve, l);
  }
  label_out[i] = label;
}

#version 450
// The rendered segmentation map L (paper §III-D): each pixel's winning surfel (the index image
// of a map rendering at the current pose) gives its segment label, resolved through merges
// (resolve[l] = the label l now stands for); φ = NO_LABEL where no surfel or no label.
#include "common/label.glsl"
#include "common/fusion_params.glsl"
#include "common/surfel.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer IndexIn { uint index_in[]; };
layout(std430, binding = 1) readonly buffer Surfels { Surfel surfels[]; };
layout(std430, binding = 2) readonly buffer Resolve { uint resolve[]; };
layout(std430, binding = 3) writeonly buffer LabelOut { uint label_out[]; };
layout(push_constant) uniform Push { LabelRenderParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  const uint s = index_in[i];
  uint label = SEMAP_NO_LABEL;
  if (s != 0xFFFFFFFFu) {
    const uint l = surfel_label_decode(surfels[s].label_created.x);
    if (l < p.label_capacity) label = resolve[l];
  }
  label_out[i] = label;
}

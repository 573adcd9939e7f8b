#version 450
// Surfels take their frame segment's label during fusion (DESIGN.md "Segments and labels"):
// every surfel visible at the current pose (within a depth tolerance of the rendered closest
// depth at its projection, common/camera.glsl visible_at) observes the frame label of that
// pixel (label propagation's result) and updates its label and label confidence
// (common/label.glsl label_observe); an unlabelled surfel on an unlabelled pixel borrows the
// nearest labelled pixel on its surface within SEMAP_LABEL_FILL_RADIUS. One invocation per surfel, so no two pixels race on one
// surfel. Label and confidence live in label_created.x (label + 1) and label_created.z.
#include "common/camera.glsl"
#include "common/label.glsl"
#include "common/segment_params.glsl"
#include "common/surfel.glsl"
#include "common/texel_reads.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) buffer Surfels { Surfel surfels[]; };  // written: the label words
// Read through texel views in segment/label_write_texels (common/texel_reads.glsl): the depth,
// the labels, and binding 0's surfels as rows of words (position, label).
INPUT_UINT(1, DepthIn, depth_in);  // rendered depth (float bits)
INPUT_UINT(2, FrameLabels, frame_labels);
INPUT_UVEC4(3, SurfelRows, surfel_rows_in);
layout(push_constant) uniform Push { LabelWriteParams p; };

void main() {
  const uint s = gl_GlobalInvocationID.x;
  if (s >= p.surfel_count) return;
  const vec3 pos = uintBitsToFloat(LOAD4(surfel_rows_in, s * 4u).xyz);
  const uvec4 label_row = LOAD4(surfel_rows_in, s * 4u + 3u);  // label_created
  const vec3 q = vec3(p.world_to_camera * vec4(pos, 1.0f));
  if (q.z <= 0.0f) return;
  const vec2 uv = project(p.intrinsics, q);
  const int x = int(floor(uv.x + 0.5f)), y = int(floor(uv.y + 0.5f));
  if (x < 0 || y < 0 || x >= int(p.width) || y >= int(p.height)) return;
  const uint i = uint(y) * p.width + uint(x);
  if (!visible_at(q.z, LOAD1(depth_in, i), p.depth_tol_abs, p.depth_tol_rel)) return;
  uint seen = LOAD1(frame_labels, i);
  if (seen >= p.label_capacity) seen = SEMAP_NO_LABEL;
  const uint held = surfel_label_decode(label_row.x);
  if (seen == SEMAP_NO_LABEL && label_may_borrow(held, label_row.z)) {
    // The nearest labelled pixel on the same surface (first in scan order among equals).
    int best = 1 << 30;
    for (int dy = -SEMAP_LABEL_FILL_RADIUS; dy <= SEMAP_LABEL_FILL_RADIUS; ++dy)
      for (int dx = -SEMAP_LABEL_FILL_RADIUS; dx <= SEMAP_LABEL_FILL_RADIUS; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= int(p.width) || ny >= int(p.height) || dx * dx + dy * dy >= best) continue;
        const uint j = uint(ny) * p.width + uint(nx);
        const uint l = LOAD1(frame_labels, j);
        if (l >= p.label_capacity || !on_rendered_surface(q.z, LOAD1(depth_in, j), p.depth_tol_abs, p.depth_tol_rel)) continue;
        best = dx * dx + dy * dy;
        seen = l;
      }
  }
  const uvec2 next = label_observe(held, label_row.z, seen, p.max_confidence);
  // Most visible surfels of a settled map keep their label at full confidence: only a change is
  // written (a CPU device stores lane by lane).
  const uint encoded = surfel_label_encode(next.x);
  if (encoded != label_row.x) surfels[s].label_created.x = encoded;
  if (next.y != label_row.z) surfels[s].label_created.z = next.y;
}

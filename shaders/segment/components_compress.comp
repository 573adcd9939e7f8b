#version 450
// Pass 3 of the union-find components: every pixel points straight at its root, the smallest
// pixel index of its component, so a component's label is the same whatever the scheduling;
// and area[root] counts the component's pixels (area zeroed by the host before).
//
// The count is one atomic per distinct root in a subgroup, not one per pixel: the lanes of a
// subgroup (neighbouring pixels, mostly one component) take the smallest root still pending,
// count its lanes with subgroupAdd and one of them adds that. On a CPU device each atomic runs
// lane by lane, and a frame has 76,800 pixels but a few hundred components.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) coherent buffer Labels { uint labels[]; };
layout(std430, binding = 1) buffer Area { uint area[]; };
layout(push_constant) uniform Push { ComponentParams p; };

const uint NO_LABEL = 0xFFFFFFFFu;

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  uint a = labels[i];
  if (a != NO_LABEL) {
    uint next = labels[a];
    while (next != a) {
      a = next;
      next = labels[a];
    }
    labels[i] = a;
  }
  // Every lane still active takes part in each subgroupMin, so the loop is uniform in the subgroup.
  bool pending = a != NO_LABEL;
  for (;;) {
    const uint root = subgroupMin(pending ? a : NO_LABEL);
    if (root == NO_LABEL) break;
    if (pending && a == root) {
      const uint pixels = subgroupAdd(1u);
      if (subgroupElect()) atomicAdd(area[root], pixels);
      pending = false;
    }
  }
}

#version 450
// Pass 2 of the union-find components: each non-edge pixel unites its tree with those of its
// left and upper non-edge neighbours. Roots are linked towards the smaller index with
// atomicMin, retried until the link holds, so concurrent unions cannot lose a merge.
#include "common/segment_params.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer EdgeIn { uint edge_in[]; };
layout(std430, binding = 1) coherent buffer Labels { uint labels[]; };
layout(push_constant) uniform Push { ComponentParams p; };

uint find_root(uint a) {
  uint next = labels[a];
  while (next != a) {
    a = next;
    next = labels[a];
  }
  return a;
}

void unite(uint a, uint b) {
  bool done = false;
  while (!done) {
    a = find_root(a);
    b = find_root(b);
    if (a < b) {
      const uint old = atomicMin(labels[b], a);
      done = old == b;  // b was still a root: now it hangs under a
      b = old;
    } else if (b < a) {
      const uint old = atomicMin(labels[a], b);
      done = old == a;
      a = old;
    } else {
      done = true;
    }
  }
}

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const uint i = xy.y * p.width + xy.x;
  if (edge_in[i] != 0u) return;
  if (xy.x > 0u && edge_in[i - 1u] == 0u) unite(i, i - 1u);
  if (xy.y > 0u && edge_in[i - p.width] == 0u) unite(i, i - p.width);
}

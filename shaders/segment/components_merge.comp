#version 450
// Pass 2 of the block-based union-find components: every pixel pair straddling a tile border
// unites their trees, one invocation per pair — first the pairs across horizontal borders,
// then those across vertical ones — so no invocation idles on a tile's interior. Roots are linked towards
// the smaller index with atomicMin, retried until the link holds, so concurrent unions cannot
// lose a merge; finds halve their paths as they go (a non-root only ever points at an
// ancestor, so the shortcut is safe under concurrency).
#include "common/segment_params.glsl"

layout(local_size_x_id = 0) in;
layout(std430, binding = 0) readonly buffer EdgeIn { uint edge_in[]; };
layout(std430, binding = 1) coherent buffer Labels { uint labels[]; };
layout(push_constant) uniform Push { ComponentParams p; };

uint find_root(uint a) {
  uint parent = labels[a];
  while (parent != a) {
    const uint grandparent = labels[parent];
    if (grandparent != parent) labels[a] = grandparent;  // path halving
    a = parent;
    parent = grandparent;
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
  const uint k = gl_GlobalInvocationID.x;
  const uint rows = (p.height - 1u) / p.tile_height;   // horizontal borders inside the image
  const uint columns = (p.width - 1u) / p.tile_width;  // vertical borders
  uint i, j;
  if (k < rows * p.width) {
    const uint y = (k / p.width + 1u) * p.tile_height;
    i = y * p.width + k % p.width;
    j = i - p.width;
  } else if (k < rows * p.width + columns * p.height) {
    const uint m = k - rows * p.width;
    const uint x = (m / p.height + 1u) * p.tile_width;
    i = (m % p.height) * p.width + x;
    j = i - 1u;
  } else {
    return;
  }
  if (edge_in[i] == 0u && edge_in[j] == 0u) unite(i, j);
}

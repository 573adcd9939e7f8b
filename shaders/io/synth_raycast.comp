#version 450
// Nearest room surface per pixel by testing every triangle (common/synth_raycast.glsl): depth in
// metres (0 where nothing is hit) and the index of the room face hit (-1 where none).
#include "common/synth_raycast.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(std430, binding = 0) readonly buffer TrianglesIn { SynthTriangle triangles_in[]; };
layout(std430, binding = 1) writeonly buffer DepthOut { float depth_out[]; };
layout(std430, binding = 2) writeonly buffer FaceOut { int face_out[]; };
layout(push_constant) uniform Push { RaycastParams p; };

void main() {
  const uvec2 xy = gl_GlobalInvocationID.xy;
  if (xy.x >= p.width || xy.y >= p.height) return;
  const vec3 o = vec3(p.eye);
  const vec3 d = pixel_ray(p, float(xy.x), float(xy.y));
  float best = 1e30f;
  int face = -1;
  for (uint i = 0u; i < p.triangles; ++i) {
    const SynthTriangle t = triangles_in[i];
    const float hit = ray_triangle(o, d, vec3(t.a), vec3(t.b), vec3(t.c));
    if (hit > 0.0f && hit < best) {
      best = hit;
      face = int(t.a.w);
    }
  }
  const uint idx = xy.y * p.width + xy.x;
  depth_out[idx] = face >= 0 ? best : 0.0f;
  face_out[idx] = face;
}

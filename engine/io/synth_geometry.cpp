#include "io/synth_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace semap::io::synth {

std::uint16_t Builder::material(Material m) {
  m.seed = std::uint32_t(rng_.next());
  room_.materials.push_back(m);
  return std::uint16_t(room_.materials.size() - 1);
}

void Builder::quad(glm::vec3 o, glm::vec3 u, glm::vec3 v, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat,
                   bool no_depth) {
  Face f;
  f.corners[0] = o, f.corners[1] = o + u, f.corners[2] = o + u + v, f.corners[3] = o + v;
  f.count = 4;
  f.normal = glm::normalize(glm::cross(u, v));
  f.origin = o, f.u_axis = glm::normalize(u), f.v_axis = glm::normalize(v);
  f.cls = cls, f.instance = inst, f.material = mat, f.no_depth = no_depth;
  room_.faces.push_back(f);
}

void Builder::box(glm::vec3 c, glm::vec3 h, float yaw, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat,
                  bool bottom) {
  const glm::vec3 ex{std::cos(yaw), std::sin(yaw), 0.0f}, ey{-std::sin(yaw), std::cos(yaw), 0.0f}, ez = up;
  const glm::vec3 x = h.x * ex, y = h.y * ey, z = h.z * ez;
  quad(c + x - y - z, 2.0f * y, 2.0f * z, cls, inst, mat);
  quad(c - x + y - z, -2.0f * y, 2.0f * z, cls, inst, mat);
  quad(c + y + x - z, -2.0f * x, 2.0f * z, cls, inst, mat);
  quad(c - y - x - z, 2.0f * x, 2.0f * z, cls, inst, mat);
  quad(c + z - x - y, 2.0f * x, 2.0f * y, cls, inst, mat);
  if (bottom) quad(c - z - x + y, 2.0f * x, -2.0f * y, cls, inst, mat);
}

void Builder::cylinder(glm::vec3 base, float r, float height, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat) {
  constexpr int sides = 8;
  const float phase = rng_.uniform(0.0f, pi);
  std::array<glm::vec3, sides> ring;
  for (int k = 0; k < sides; ++k) {
    const float a = phase + 2.0f * pi * float(k) / sides;
    ring[k] = base + r * glm::vec3(std::cos(a), std::sin(a), 0.0f);
  }
  for (int k = 0; k < sides; ++k) quad(ring[k], ring[(k + 1) % sides] - ring[k], height * up, cls, inst, mat);
  Face top;
  for (int k = 0; k < sides; ++k) top.corners[k] = ring[k] + height * up;
  top.count = sides;
  top.normal = up;
  top.origin = base + height * up, top.u_axis = {1, 0, 0}, top.v_axis = {0, 1, 0};
  top.cls = cls, top.instance = inst, top.material = mat;
  room_.faces.push_back(top);
}

float distance_to_face(const Face& f, glm::vec3 p) {
  const float plane = glm::dot(p - f.corners[0], f.normal);
  const glm::vec3 q = p - plane * f.normal;
  // Inside test: q on the inner side of every edge.
  bool inside = true;
  float edge_dist = 1e30f;
  for (int i = 0; i < f.count; ++i) {
    const glm::vec3 a = f.corners[i], b = f.corners[(i + 1) % f.count];
    if (glm::dot(glm::cross(b - a, q - a), f.normal) < 0.0f) inside = false;
    const glm::vec3 ab = b - a;
    const float t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
    edge_dist = std::min(edge_dist, glm::length(p - (a + t * ab)));
  }
  return inside ? std::abs(plane) : edge_dist;
}

}  // namespace semap::io::synth

// The room's shell: floor, ceiling, walls with their windows, and the lights.
#include "io/synth_room.hpp"

#include "base/classes.hpp"

#include <algorithm>
#include <cmath>

namespace semap::io::synth {

void RoomGenerator::plan_windows() {
  Rng& r = b_.rng();
  const int count = r.integer(1, 2);
  const int first = r.integer(0, 3);
  for (int k = 0; k < count; ++k) {
    const int wi = (first + 2 * k) % 4;  // opposite walls when there are two
    const Wall& wall = walls_[wi];
    const float width = std::min(r.uniform(0.8f, 1.7f), wall.length - 1.0f);
    const float s0 = r.uniform(0.4f, wall.length - width - 0.4f);
    const float sill = r.uniform(0.75f, 1.0f);
    const float top = std::min(room_.size.z - 0.25f, sill + r.uniform(1.0f, 1.5f));
    openings_[wi].push_back({s0, s0 + width, sill, top});
  }
}

void RoomGenerator::shell() {
  const glm::vec3 s = room_.size;
  b_.quad({0, 0, 0}, {s.x, 0, 0}, {0, s.y, 0}, cls::floor, b_.instance(), b_.material(pal_.floor()));
  b_.quad({0, 0, s.z}, {0, s.y, 0}, {s.x, 0, 0}, cls::ceiling, b_.instance(), b_.material(pal_.ceiling()));
  const std::uint16_t wall_mat = b_.material(pal_.wall());
  const bool accent = b_.rng().chance(0.3f);
  const int accent_wall = b_.rng().integer(0, 3);
  const std::uint16_t accent_mat = b_.material(pal_.wall());
  const std::uint16_t frame_mat = b_.material(b_.rng().chance(0.6f) ? pal_.painted() : pal_.wood());
  for (int wi = 0; wi < 4; ++wi) {
    const Wall& w = walls_[wi];
    const std::uint16_t inst = b_.instance();
    const std::uint16_t mat = accent && wi == accent_wall ? accent_mat : wall_mat;
    auto piece = [&](float sa, float sb, float za, float zb) {
      if (sb - sa > 1e-4f && zb - za > 1e-4f)
        b_.quad(w.at(sa, 0, za), (sb - sa) * w.dir, (zb - za) * up, cls::wall, inst, mat);
    };
    float along = 0.0f;
    for (const Opening& o : openings_[wi]) {
      piece(along, o.s0, 0.0f, s_height());
      piece(o.s0, o.s1, 0.0f, o.z0);
      piece(o.s0, o.s1, o.z1, s_height());
      window(w, o, inst, mat, frame_mat);
      along = o.s1;
    }
    piece(along, w.length, 0.0f, s_height());
    // Skirting board along the foot of the wall.
    if (b_.rng().chance(0.6f) || wi == 0) skirting(w, wi);
  }
}

void RoomGenerator::skirting(const Wall& w, int wi) {
  if (!skirting_mat_) skirting_mat_ = b_.material(pal_.painted());
  const float hgt = 0.08f;
  float s = 0.0f;
  (void)wi;
  b_.quad(w.at(s, 0.012f, 0.0f), w.length * w.dir, hgt * up, cls::wall, b_.instance(), *skirting_mat_);
}

void RoomGenerator::window(const Wall& w, const Opening& o, std::uint16_t wall_inst, std::uint16_t wall_mat, std::uint16_t frame_mat) {
  const float recess = 0.15f, width = o.s1 - o.s0, height = o.z1 - o.z0;
  // Reveals: the wall's thickness around the opening, facing into it.
  b_.quad(w.at(o.s0, -recess, o.z0), height * up, recess * w.inward, cls::wall, wall_inst, wall_mat);
  b_.quad(w.at(o.s1, -recess, o.z0), recess * w.inward, height * up, cls::wall, wall_inst, wall_mat);
  b_.quad(w.at(o.s0, -recess, o.z0), recess * w.inward, width * w.dir, cls::wall, wall_inst, wall_mat);
  b_.quad(w.at(o.s0, -recess, o.z1), width * w.dir, recess * w.inward, cls::wall, wall_inst, wall_mat);
  // The glass: the sensor sees nothing; the camera sees the outdoors.
  const std::uint16_t inst = b_.instance();
  b_.quad(w.at(o.s0, -recess, o.z0), width * w.dir, height * up, cls::window, inst, b_.material(pal_.outdoors()), true);
  // Frame and bars, part of the window.
  const float t = 0.05f, n = -recess + 0.035f;
  auto bar = [&](float sa, float sb, float za, float zb) {
    const glm::vec3 c = w.at(0.5f * (sa + sb), n, 0.5f * (za + zb));
    b_.box(c, {0.5f * (sb - sa), 0.03f, 0.5f * (zb - za)}, w.yaw(), cls::window, inst, frame_mat, true);
  };
  bar(o.s0, o.s0 + t, o.z0, o.z1);
  bar(o.s1 - t, o.s1, o.z0, o.z1);
  bar(o.s0 + t, o.s1 - t, o.z0, o.z0 + t);
  bar(o.s0 + t, o.s1 - t, o.z1 - t, o.z1);
  if (width > 1.0f) bar(0.5f * (o.s0 + o.s1) - 0.025f, 0.5f * (o.s0 + o.s1) + 0.025f, o.z0 + t, o.z1 - t);
  if (b_.rng().chance(0.5f)) {
    const float zm = o.z0 + height * b_.rng().uniform(0.55f, 0.7f);
    bar(o.s0 + t, o.s1 - t, zm - 0.02f, zm + 0.02f);
  }
  // Sill board inside.
  const std::uint16_t sill_inst = b_.instance();
  b_.box(w.at(0.5f * (o.s0 + o.s1), 0.04f, o.z0 - 0.015f), {0.5f * width + 0.06f, 0.06f, 0.015f}, w.yaw(),
         cls::window, sill_inst, frame_mat, true);
}

void RoomGenerator::lights() {
  Rng& r = b_.rng();
  const glm::vec3 s = room_.size;
  const float warm = r.uniform(0.0f, 0.15f);
  const int count = r.integer(1, 2);
  for (int i = 0; i < count; ++i) {
    const glm::vec3 p{s.x * (count == 1 ? 0.5f : 0.3f + 0.4f * float(i)) + r.uniform(-0.3f, 0.3f),
                      s.y * 0.5f + r.uniform(-0.4f, 0.4f), s.z - 0.25f};
    room_.lights.push_back({p, glm::vec3(1.0f + warm, 1.0f, 1.0f - warm) * r.uniform(1.6f, 2.6f) / float(count)});
    // The lamp itself, hanging from the ceiling: an object.
    const std::uint16_t inst = b_.instance();
    Material m = pal_.vivid();
    m.base = glm::mix(m.base, glm::vec3(0.95f), 0.6f);
    m.emissive = 0.7f;
    b_.cylinder(p + glm::vec3(0, 0, 0.02f), r.uniform(0.12f, 0.25f), 0.15f, cls::objects, inst, b_.material(m));
    b_.cylinder(p + glm::vec3(0, 0, 0.17f), 0.015f, s.z - p.z - 0.17f, cls::objects, inst, b_.material(pal_.painted()));
  }
  for (int wi = 0; wi < 4; ++wi)
    for (const Opening& o : openings_[wi])
      room_.lights.push_back({walls_[wi].at(0.5f * (o.s0 + o.s1), 0.6f, 0.5f * (o.z0 + o.z1)),
                              glm::vec3(0.85f, 0.9f, 1.0f) * r.uniform(0.4f, 0.9f)});
  room_.ambient = glm::vec3(r.uniform(0.3f, 0.45f));
}

}  // namespace semap::io::synth

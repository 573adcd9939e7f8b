// The furniture classes: bed, sofa and armchair, desk and table with chairs, TV stand, bookshelf
// and cabinet, each built from boxes in the frame of the wall it stands against.
#include "io/synth_room.hpp"

#include "base/classes.hpp"

#include <algorithm>
#include <cmath>

namespace semap::io::synth {

bool RoomGenerator::bed(int wi, float s) {
  Rng& r = b_.rng();
  const Wall& w = walls_[wi];
  const float width = r.uniform(1.0f, 1.8f), length = r.uniform(1.9f, 2.1f);
  const float base_h = r.uniform(0.25f, 0.4f), mattress = r.uniform(0.15f, 0.25f);
  const float head_h = r.uniform(0.8f, 1.15f);
  if (!claim(wi, s, s + width, length, head_h)) return false;
  const std::uint16_t inst = b_.instance();
  const float yaw = w.yaw(), sc = s + 0.5f * width;
  const std::uint16_t frame = b_.material(pal_.furniture());
  b_.box(w.at(sc, 0.5f * length, 0.5f * base_h), {0.5f * width, 0.5f * length, 0.5f * base_h}, yaw, cls::bed, inst, frame);
  b_.box(w.at(sc, 0.04f, 0.5f * head_h), {0.5f * width, 0.04f, 0.5f * head_h}, yaw, cls::bed, inst, frame);
  const std::uint16_t sheet = b_.material(pal_.fabric(0.0f, 0.4f, 0.5f, 0.95f));
  b_.box(w.at(sc, 0.5f * length + 0.04f, base_h + 0.5f * mattress), {0.5f * width - 0.02f, 0.5f * length - 0.06f, 0.5f * mattress},
         yaw, cls::bed, inst, sheet);
  const std::uint16_t blanket = b_.material(pal_.fabric());
  const float cover = length * r.uniform(0.5f, 0.7f);
  b_.box(w.at(sc, length - 0.5f * cover, base_h + mattress + 0.02f), {0.5f * width + 0.01f, 0.5f * cover, 0.03f}, yaw,
         cls::bed, inst, blanket);
  const int pillows = width > 1.3f ? 2 : 1;
  const std::uint16_t pillow = b_.material(pal_.fabric(0.0f, 0.3f, 0.6f, 0.95f));
  for (int k = 0; k < pillows; ++k) {
    const float pw = width / float(pillows) - 0.1f;
    const float ps = s + (float(k) + 0.5f) * width / float(pillows);
    b_.box(w.at(ps, 0.3f, base_h + mattress + 0.06f), {0.5f * pw, 0.2f, 0.06f}, yaw, cls::bed, inst, pillow);
  }
  // A nightstand with a lamp beside it, when there is room.
  const float ns = r.chance(0.5f) ? s - 0.55f : s + width + 0.05f;
  if (ns > 0.05f && claim(wi, ns, ns + 0.5f, 0.45f, 0.55f)) {
    const std::uint16_t ninst = b_.instance();
    b_.box(w.at(ns + 0.25f, 0.225f, 0.275f), {0.25f, 0.225f, 0.275f}, yaw, cls::furniture, ninst, frame);
    lamp(w.at(ns + 0.25f, 0.22f, 0.55f));
  }
  return true;
}

void RoomGenerator::lamp(glm::vec3 base) {
  Rng& r = b_.rng();
  const std::uint16_t inst = b_.instance();
  b_.cylinder(base, 0.07f, 0.02f, cls::objects, inst, b_.material(pal_.painted()));
  b_.cylinder(base + glm::vec3(0, 0, 0.02f), 0.012f, 0.25f, cls::objects, inst, b_.material(pal_.painted()));
  Material shade = pal_.fabric(0.0f, 0.4f, 0.6f, 0.95f);
  shade.emissive = 0.3f;
  b_.cylinder(base + glm::vec3(0, 0, 0.22f), r.uniform(0.1f, 0.15f), 0.18f, cls::objects, inst, b_.material(shade));
}

bool RoomGenerator::sofa(int wi, float s) {
  Rng& r = b_.rng();
  const Wall& w = walls_[wi];
  const float width = r.uniform(1.5f, 2.3f), depth = r.uniform(0.8f, 0.95f);
  const float seat_h = r.uniform(0.38f, 0.46f), back_h = r.uniform(0.75f, 0.95f), arm_h = r.uniform(0.55f, 0.68f);
  const float arm_w = r.uniform(0.12f, 0.22f), back_t = r.uniform(0.15f, 0.25f);
  if (!claim(wi, s, s + width, depth, back_h)) return false;
  const std::uint16_t inst = b_.instance(), mat = b_.material(pal_.fabric());
  const float yaw = w.yaw(), sc = s + 0.5f * width;
  b_.box(w.at(sc, 0.5f * depth, 0.5f * (seat_h - 0.12f)), {0.5f * width, 0.5f * depth, 0.5f * (seat_h - 0.12f)}, yaw,
         cls::sofa, inst, mat);
  b_.box(w.at(sc, 0.5f * back_t, 0.5f * back_h), {0.5f * width, 0.5f * back_t, 0.5f * back_h}, yaw, cls::sofa, inst, mat);
  for (float side : {-1.0f, 1.0f})
    b_.box(w.at(sc + side * (0.5f * width - 0.5f * arm_w), 0.5f * depth, 0.5f * arm_h), {0.5f * arm_w, 0.5f * depth, 0.5f * arm_h},
           yaw, cls::sofa, inst, mat);
  const int cushions = width > 1.9f ? 3 : 2;
  const float inner = width - 2.0f * arm_w;
  for (int k = 0; k < cushions; ++k) {
    const float cs = s + arm_w + (float(k) + 0.5f) * inner / float(cushions);
    b_.box(w.at(cs, back_t + 0.5f * (depth - back_t), seat_h - 0.06f),
           {0.5f * inner / float(cushions) - 0.01f, 0.5f * (depth - back_t) - 0.01f, 0.06f}, yaw, cls::sofa, inst, mat);
  }
  if (r.chance(0.6f)) {  // a throw pillow: an object on the sofa
    b_.box(w.at(s + arm_w + 0.25f, back_t + 0.1f, seat_h + 0.18f), {0.18f, 0.06f, 0.16f}, yaw + 0.2f, cls::objects,
           b_.instance(), b_.material(pal_.fabric()));
  }
  return true;
}

bool RoomGenerator::desk(int wi, float s) {
  Rng& r = b_.rng();
  const Wall& w = walls_[wi];
  const float width = r.uniform(0.9f, 1.4f), depth = r.uniform(0.5f, 0.7f), height = r.uniform(0.72f, 0.78f);
  if (!claim(wi, s, s + width, depth + 0.6f, height)) return false;  // room for the chair
  const std::uint16_t inst = b_.instance(), mat = b_.material(pal_.furniture());
  const float yaw = w.yaw(), sc = s + 0.5f * width, top = 0.03f;
  b_.box(w.at(sc, 0.5f * depth, height - 0.5f * top), {0.5f * width, 0.5f * depth, 0.5f * top}, yaw, cls::table, inst, mat, true);
  for (float side : {-1.0f, 1.0f})
    for (float n : {0.05f, depth - 0.05f})
      b_.box(w.at(sc + side * (0.5f * width - 0.04f), n, 0.5f * (height - top)), {0.02f, 0.02f, 0.5f * (height - top)}, yaw,
             cls::table, inst, mat);
  const int things = r.integer(1, 4);
  for (int k = 0; k < things; ++k)
    clutter_on(w.at(s + r.uniform(0.15f, width - 0.15f), r.uniform(0.1f, depth - 0.1f), height), 0.1f, yaw);
  if (r.chance(0.5f)) books_on(w.at(s + r.uniform(0.2f, width - 0.2f), r.uniform(0.15f, depth - 0.15f), height));
  // The chair faces the wall (towards the desk): its front is -inward.
  const glm::vec3 p = w.at(sc + r.uniform(-0.2f, 0.2f), depth + r.uniform(0.1f, 0.3f), 0.0f);
  chair(p, std::atan2(-w.inward.y, -w.inward.x) + r.uniform(-0.3f, 0.3f),
        b_.material(r.chance(0.4f) ? pal_.fabric() : pal_.furniture()));
  return true;
}

bool RoomGenerator::armchair(int wi, float s) {
  Rng& r = b_.rng();
  const Wall& w = walls_[wi];
  const float width = r.uniform(0.75f, 1.0f), depth = r.uniform(0.75f, 0.9f);
  const float seat_h = r.uniform(0.38f, 0.45f), back_h = r.uniform(0.8f, 1.0f), arm_h = r.uniform(0.55f, 0.65f);
  if (!claim(wi, s, s + width, depth, back_h)) return false;
  const std::uint16_t inst = b_.instance(), mat = b_.material(pal_.fabric());
  const float yaw = w.yaw(), sc = s + 0.5f * width, arm = 0.15f, back = 0.18f;
  b_.box(w.at(sc, 0.5f * depth, 0.5f * seat_h), {0.5f * width, 0.5f * depth, 0.5f * seat_h}, yaw, cls::sofa, inst, mat);
  b_.box(w.at(sc, 0.5f * back, 0.5f * back_h), {0.5f * width, 0.5f * back, 0.5f * back_h}, yaw, cls::sofa, inst, mat);
  for (float side : {-1.0f, 1.0f})
    b_.box(w.at(sc + side * (0.5f * width - 0.5f * arm), 0.5f * depth, 0.5f * arm_h), {0.5f * arm, 0.5f * depth, 0.5f * arm_h},
           yaw, cls::sofa, inst, mat);
  return true;
}

bool RoomGenerator::tv_stand(int wi, float s) {
  Rng& r = b_.rng();
  const Wall& w = walls_[wi];
  const float yaw = w.yaw();
  const float tv_w = r.uniform(0.7f, 1.3f), tv_h = tv_w * 9.0f / 16.0f;
  const bool on_wall = r.chance(0.35f);
  const float stand_w = std::max(tv_w + 0.1f, r.uniform(1.0f, 1.6f)), stand_h = r.uniform(0.4f, 0.6f);
  const float total_h = on_wall ? 1.6f : stand_h + tv_h + 0.1f;
  if (!claim(wi, s, s + stand_w, 0.45f, total_h)) return false;
  const float sc = s + 0.5f * stand_w;
  const std::uint16_t stand_inst = b_.instance();
  const std::uint16_t stand_mat = b_.material(pal_.furniture());
  b_.box(w.at(sc, 0.225f, 0.5f * stand_h), {0.5f * stand_w, 0.225f, 0.5f * stand_h}, yaw, cls::furniture, stand_inst,
         stand_mat);
  const std::uint16_t tv = b_.instance();
  const std::uint16_t bezel = b_.material(Material{Pattern::plain, glm::vec3(r.uniform(0.02f, 0.2f)), glm::vec3(0.05f),
                                                   4.0f, 0.05f, 0.3f, 0.05f, 0.0f, 0});
  const std::uint16_t screen = b_.material(pal_.screen(r.chance(0.3f)));
  const float thick = r.uniform(0.03f, 0.07f);
  const float base_z = on_wall ? r.uniform(1.0f, 1.3f) : stand_h + 0.08f;
  const float n = on_wall ? 0.5f * thick + 0.02f : 0.2f;
  b_.box(w.at(sc, n, base_z + 0.5f * tv_h), {0.5f * tv_w, 0.5f * thick, 0.5f * tv_h}, yaw, cls::tv, tv, bezel, true);
  // The screen: a panel just proud of the bezel's front.
  const glm::vec3 front = w.at(sc, n + 0.5f * thick + 0.002f, base_z + 0.5f * tv_h);
  const glm::vec3 ex = glm::vec3(std::cos(yaw), std::sin(yaw), 0.0f);
  const float sw = tv_w - 0.04f, sh = tv_h - 0.04f;
  b_.quad(front - 0.5f * sw * ex - 0.5f * sh * up, sh * up, sw * ex, cls::tv, tv, screen);  // up x ex faces into the room
  if (!on_wall) {
    b_.box(w.at(sc, n, stand_h + 0.04f), {0.12f, 0.08f, 0.04f}, yaw, cls::tv, tv, bezel);
    if (r.chance(0.7f)) clutter_on(w.at(sc + 0.5f * stand_w - 0.15f, 0.25f, stand_h), 0.12f, yaw);
  }
  return true;
}

bool RoomGenerator::bookshelf(int wi, float s) {
  Rng& r = b_.rng();
  const Wall& w = walls_[wi];
  const float width = r.uniform(0.6f, 1.2f), depth = r.uniform(0.28f, 0.38f), height = r.uniform(1.2f, 2.0f);
  if (!claim(wi, s, s + width, depth, height)) return false;
  const std::uint16_t inst = b_.instance(), mat = b_.material(pal_.furniture());
  const float yaw = w.yaw(), sc = s + 0.5f * width, t = 0.02f;
  b_.box(w.at(sc, 0.01f, 0.5f * height), {0.5f * width, 0.01f, 0.5f * height}, yaw, cls::furniture, inst, mat);
  for (float side : {-1.0f, 1.0f})
    b_.box(w.at(sc + side * (0.5f * width - 0.5f * t), 0.5f * depth, 0.5f * height), {0.5f * t, 0.5f * depth, 0.5f * height},
           yaw, cls::furniture, inst, mat, true);
  const int shelves = std::max(2, int(height / r.uniform(0.3f, 0.42f)));
  const float pitch = (height - t) / float(shelves);
  for (int k = 0; k <= shelves; ++k) {
    const float z = float(k) * pitch;
    b_.box(w.at(sc, 0.5f * depth, z + 0.5f * t), {0.5f * width - t, 0.5f * depth, 0.5f * t}, yaw, cls::furniture, inst, mat,
           true);
    if (k < shelves) fill_shelf(w, s + t, s + width - t, z + t, pitch - t - 0.02f, depth);
  }
  return true;
}

void RoomGenerator::fill_shelf(const Wall& w, float s0, float s1, float z, float clearance, float depth) {
  Rng& r = b_.rng();
  const float yaw = w.yaw();
  float s = s0 + r.uniform(0.0f, 0.1f);
  while (s < s1 - 0.03f) {
    if (r.chance(0.12f)) {  // a gap, sometimes an object in it
      const float gap = r.uniform(0.05f, 0.2f);
      if (r.chance(0.5f) && s + gap < s1) {
        const float ow = std::min(gap - 0.01f, 0.1f);
        if (ow > 0.03f)
          b_.box(w.at(s + 0.5f * gap, 0.5f * depth, z + 0.5f * std::min(clearance, 0.12f)),
                 {0.5f * ow, 0.5f * ow, 0.5f * std::min(clearance, 0.12f)}, yaw, cls::objects, b_.instance(),
                 b_.material(pal_.vivid()));
      }
      s += gap;
      continue;
    }
    const int run = r.integer(3, 12);
    const float bh_base = std::min(clearance, r.uniform(0.15f, 0.3f));
    for (int k = 0; k < run && s < s1 - 0.03f; ++k) {
      const float bw = std::min(r.uniform(0.015f, 0.05f), s1 - s);
      const float bh = std::min(clearance, bh_base * r.uniform(0.85f, 1.1f));
      const float bd = std::min(depth - 0.03f, r.uniform(0.14f, 0.24f));
      b_.box(w.at(s + 0.5f * bw, depth - 0.5f * bd - 0.01f, z + 0.5f * bh), {0.5f * bw - 0.001f, 0.5f * bd, 0.5f * bh}, yaw,
             cls::books, b_.instance(), b_.material(pal_.vivid()));
      s += bw;
    }
  }
}

bool RoomGenerator::cabinet(int wi, float s) {
  Rng& r = b_.rng();
  const Wall& w = walls_[wi];
  const bool tall = r.chance(0.35f);
  const float width = r.uniform(0.5f, 1.2f), depth = r.uniform(0.4f, 0.58f);
  const float height = tall ? r.uniform(1.7f, 2.1f) : r.uniform(0.6f, 1.0f);
  if (!claim(wi, s, s + width, depth, height)) return false;
  const std::uint16_t inst = b_.instance(), mat = b_.material(pal_.furniture());
  const float yaw = w.yaw(), sc = s + 0.5f * width;
  b_.box(w.at(sc, 0.5f * depth, 0.5f * height + 0.05f), {0.5f * width, 0.5f * depth, 0.5f * height - 0.05f}, yaw,
         cls::furniture, inst, mat);
  b_.box(w.at(sc, 0.5f * depth - 0.03f, 0.025f), {0.5f * width - 0.03f, 0.5f * depth - 0.03f, 0.025f}, yaw, cls::furniture,
         inst, mat);
  // Doors or drawers: handles and a shallow groove between doors.
  const int doors = width > 0.8f ? 2 : 1;
  const std::uint16_t handle = b_.material(pal_.painted());
  const glm::vec3 ex{std::cos(yaw), std::sin(yaw), 0.0f};
  for (int k = 0; k < doors; ++k) {
    const float hs = s + width * (doors == 1 ? 0.8f : (k == 0 ? 0.45f : 0.55f));
    b_.box(w.at(hs, depth + 0.015f, std::min(height * 0.6f, 1.1f)), {0.008f, 0.015f, 0.06f}, yaw, cls::furniture, inst, handle);
  }
  if (doors == 2) {
    const glm::vec3 c = w.at(sc, depth + 0.001f, 0.1f);
    b_.quad(c - 0.003f * ex, (height - 0.1f) * up, 0.006f * ex, cls::furniture, inst,
            b_.material(Material{Pattern::plain, glm::vec3(0.05f), glm::vec3(0.05f), 1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0}));
  }
  if (!tall) {
    const int n = r.integer(0, 3);
    for (int k = 0; k < n; ++k)
      clutter_on(w.at(s + r.uniform(0.1f, width - 0.1f), r.uniform(0.12f, depth - 0.12f), height + 0.05f), 0.1f, yaw);
  }
  return true;
}

bool RoomGenerator::table_with_chairs() {
  Rng& r = b_.rng();
  const glm::vec3 s = room_.size;
  for (int attempt = 0; attempt < 60; ++attempt) {
    const float scale = attempt < 30 ? 1.0f : 0.7f;
    const float tw = r.uniform(0.8f, 1.5f) * scale, td = r.uniform(0.6f, 0.95f) * scale;
    const float th = attempt < 45 ? r.uniform(0.7f, 0.78f) : r.uniform(0.4f, 0.5f);
    const glm::vec2 c{r.uniform(0.35f * s.x, 0.65f * s.x), r.uniform(0.35f * s.y, 0.65f * s.y)};
    const float chair_room = th > 0.6f ? 0.55f : 0.0f;
    const Footprint f{{c.x - 0.5f * tw - chair_room, c.y - 0.5f * td - chair_room},
                      {c.x + 0.5f * tw + chair_room, c.y + 0.5f * td + chair_room}, th};
    if (!free(f, 0.1f)) continue;
    footprints_.push_back(f);
    const std::uint16_t inst = b_.instance(), mat = b_.material(r.chance(0.6f) ? pal_.wood() : pal_.painted());
    const float top = r.uniform(0.025f, 0.05f), leg = r.uniform(0.02f, 0.035f);
    b_.box({c.x, c.y, th - 0.5f * top}, {0.5f * tw, 0.5f * td, 0.5f * top}, 0.0f, cls::table, inst, mat, true);
    for (float sx : {-1.0f, 1.0f})
      for (float sy : {-1.0f, 1.0f})
        b_.box({c.x + sx * (0.5f * tw - 0.06f), c.y + sy * (0.5f * td - 0.06f), 0.5f * (th - top)},
               {leg, leg, 0.5f * (th - top)}, 0.0f, cls::table, inst, mat);
    b_.obstacle({f.lo, 0.0f}, {f.hi, 1.0f});
    // Things on the table: books and objects.
    const int things = r.integer(2, 5);
    for (int k = 0; k < things; ++k)
      clutter_on({c.x + r.uniform(-0.4f, 0.4f) * tw, c.y + r.uniform(-0.35f, 0.35f) * td, th}, 0.1f, r.uniform(0.0f, pi));
    if (!r.chance(0.3f)) books_on({c.x + r.uniform(-0.3f, 0.3f) * tw, c.y + r.uniform(-0.3f, 0.3f) * td, th});
    if (chair_room > 0.0f) {
      const int chairs = r.integer(2, 4);
      const std::uint16_t chair_mat = b_.material(r.chance(0.4f) ? pal_.fabric() : pal_.furniture());
      const float side_offsets[4][3] = {{0, -1, 0.5f * pi}, {0, 1, -0.5f * pi}, {-1, 0, 0.0f}, {1, 0, pi}};
      for (int k = 0; k < chairs; ++k) {
        const auto& o = side_offsets[k];
        const glm::vec2 p{c.x + o[0] * (0.5f * tw + 0.2f) + r.uniform(-0.1f, 0.1f),
                          c.y + o[1] * (0.5f * td + 0.2f) + r.uniform(-0.1f, 0.1f)};
        chair({p.x, p.y, 0.0f}, o[2] + r.uniform(-0.25f, 0.25f), chair_mat);
      }
    }
    return chair_room > 0.0f;
  }
  return false;
}

void RoomGenerator::chair(glm::vec3 p, float yaw, std::uint16_t mat) {
  Rng& r = b_.rng();
  const std::uint16_t inst = b_.instance();
  const float sw = r.uniform(0.38f, 0.46f), sh = r.uniform(0.42f, 0.48f), seat_t = r.uniform(0.03f, 0.07f);
  const float back_h = r.uniform(0.35f, 0.5f), leg = r.uniform(0.015f, 0.025f);
  const glm::vec3 ex{std::cos(yaw), std::sin(yaw), 0.0f}, ey{-std::sin(yaw), std::cos(yaw), 0.0f};
  // Local frame: ex points to the chair's front. Box yaw uses local x = ex.
  b_.box(p + glm::vec3(0, 0, sh - 0.5f * seat_t), {0.5f * sw, 0.5f * sw, 0.5f * seat_t}, yaw, cls::chair, inst, mat, true);
  for (float a : {-1.0f, 1.0f})
    for (float c : {-1.0f, 1.0f})
      b_.box(p + (0.5f * sw - 0.03f) * (a * ex + c * ey) + glm::vec3(0, 0, 0.5f * (sh - seat_t)),
             {leg, leg, 0.5f * (sh - seat_t)}, yaw, cls::chair, inst, mat);
  b_.box(p - (0.5f * sw - 0.015f) * ex + glm::vec3(0, 0, sh + 0.5f * back_h), {0.015f, 0.5f * sw, 0.5f * back_h}, yaw,
         cls::chair, inst, mat, true);
}

}  // namespace semap::io::synth

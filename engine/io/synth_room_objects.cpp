// Small things: clutter and books on surfaces, paintings on the walls, objects on the floor.
#include "io/synth_room.hpp"

#include "base/classes.hpp"

#include <algorithm>
#include <cmath>

namespace semap::io::synth {

void RoomGenerator::clutter_on(glm::vec3 base, float max_size, float yaw) {
  Rng& r = b_.rng();
  const float k = r.uniform();
  if (k < 0.2f) {  // lying books
    const int n = r.integer(1, 4);
    float z = base.z;
    for (int i = 0; i < n; ++i) {
      const float th = r.uniform(0.02f, 0.05f);
      b_.box({base.x, base.y, z + 0.5f * th}, {r.uniform(0.08f, 0.13f), r.uniform(0.1f, 0.16f), 0.5f * th},
             yaw + r.uniform(-0.3f, 0.3f), cls::books, b_.instance(), b_.material(pal_.vivid()));
      z += th;
    }
  } else if (k < 0.6f) {
    const float rad = r.uniform(0.025f, max_size * 0.6f), h = r.uniform(0.06f, 0.3f);
    b_.cylinder(base, rad, h, cls::objects, b_.instance(), b_.material(pal_.vivid()));
  } else {
    const glm::vec3 half{r.uniform(0.03f, max_size), r.uniform(0.03f, max_size), r.uniform(0.02f, 0.15f)};
    b_.box(base + glm::vec3(0, 0, half.z), half, yaw + r.uniform(-0.8f, 0.8f), cls::objects, b_.instance(),
           b_.material(pal_.vivid()));
  }
}

void RoomGenerator::books_on(glm::vec3 base) {
  Rng& r = b_.rng();
  const int n = r.integer(2, 5);
  float z = base.z;
  const float yaw = r.uniform(0.0f, pi);
  for (int i = 0; i < n; ++i) {
    const float th = r.uniform(0.015f, 0.05f);
    b_.box({base.x + r.uniform(-0.01f, 0.01f), base.y + r.uniform(-0.01f, 0.01f), z + 0.5f * th},
           {r.uniform(0.07f, 0.12f), r.uniform(0.1f, 0.15f), 0.5f * th}, yaw + r.uniform(-0.2f, 0.2f), cls::books,
           b_.instance(), b_.material(pal_.vivid()));
    z += th;
  }
}

bool RoomGenerator::painting() {
  Rng& r = b_.rng();
  for (int attempt = 0; attempt < 40; ++attempt) {
    const int wi = r.integer(0, 3);
    const Wall& w = walls_[wi];
    const float pw = r.uniform(0.3f, 1.1f), ph = r.uniform(0.3f, 0.8f);
    const float zc = r.uniform(1.2f, std::min(1.8f, room_.size.z - 0.5f * ph - 0.2f));
    const float s0 = r.uniform(0.2f, w.length - pw - 0.2f);
    if (s0 < 0.2f) continue;
    bool clear = true;
    for (const Opening& o : wall_items_[wi])  // furniture below the painting's bottom edge is fine
      if (s0 < o.s1 + 0.1f && o.s0 - 0.1f < s0 + pw && o.z1 > zc - 0.5f * ph - 0.05f) clear = false;
    for (const Opening& o : openings_[wi])
      if (s0 < o.s1 + 0.15f && o.s0 - 0.15f < s0 + pw) clear = false;
    if (!clear) continue;
    wall_items_[wi].push_back({s0, s0 + pw, zc - 0.5f * ph, zc + 0.5f * ph});
    const std::uint16_t inst = b_.instance();
    const float thick = r.uniform(0.012f, 0.03f), gap = r.uniform(0.003f, 0.01f);
    const std::uint16_t frame = b_.material(r.chance(0.5f) ? pal_.wood() : pal_.painted());
    b_.box(w.at(s0 + 0.5f * pw, gap + 0.5f * thick, zc), {0.5f * pw, 0.5f * thick, 0.5f * ph}, w.yaw(), cls::painting, inst,
           frame, true);
    const float border = r.chance(0.7f) ? r.uniform(0.02f, 0.06f) : 0.0f;
    const glm::vec3 ex{std::cos(w.yaw()), std::sin(w.yaw()), 0.0f};
    const glm::vec3 front = w.at(s0 + 0.5f * pw, gap + thick + 0.001f, zc);
    const float iw = pw - 2.0f * border, ih = ph - 2.0f * border;
    b_.quad(front - 0.5f * iw * ex - 0.5f * ih * up, ih * up, iw * ex, cls::painting, inst, b_.material(pal_.picture()));
    return true;
  }
  return false;
}

void RoomGenerator::floor_object() {
  Rng& r = b_.rng();
  for (int attempt = 0; attempt < 30; ++attempt) {
    const float size = r.uniform(0.12f, 0.4f);
    const glm::vec2 c{r.uniform(0.2f, room_.size.x - 0.2f), r.uniform(0.2f, room_.size.y - 0.2f)};
    const Footprint f{{c.x - size, c.y - size}, {c.x + size, c.y + size}, 0.5f};
    if (!free(f, 0.02f)) continue;
    footprints_.push_back(f);
    const std::uint16_t inst = b_.instance();
    const float k = r.uniform();
    if (k < 0.4f) {  // storage box
      const glm::vec3 half{size * r.uniform(0.6f, 1.0f), size * r.uniform(0.5f, 1.0f), r.uniform(0.1f, 0.3f)};
      b_.box({c.x, c.y, half.z}, half, r.uniform(0.0f, pi), cls::objects, inst, b_.material(pal_.vivid()));
    } else if (k < 0.7f) {  // bin / basket
      b_.cylinder({c.x, c.y, 0.0f}, size * 0.6f, r.uniform(0.25f, 0.45f), cls::objects, inst, b_.material(pal_.vivid()));
    } else {  // plant: pot and foliage
      const float pot = size * 0.5f;
      b_.cylinder({c.x, c.y, 0.0f}, pot, r.uniform(0.2f, 0.35f), cls::objects, inst, b_.material(pal_.vivid()));
      Material leaves = pal_.fabric(0.4f, 0.8f, 0.15f, 0.5f);
      leaves.base = glm::vec3(0.1f, 0.3f, 0.08f) * r.uniform(0.6f, 1.4f);
      leaves.second = leaves.base * 0.5f;
      leaves.pattern = Pattern::carpet;
      leaves.scale = 25.0f;
      leaves.contrast = 0.5f;
      b_.box({c.x, c.y, 0.3f + size}, glm::vec3(size * 0.9f), r.uniform(0.0f, pi), cls::objects, inst, b_.material(leaves));
    }
    b_.obstacle({f.lo, 0.0f}, {f.hi, 0.8f});
    return;
  }
}

}  // namespace semap::io::synth

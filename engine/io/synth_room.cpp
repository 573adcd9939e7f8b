// The order in which a room is furnished, and the floor-plan bookkeeping that keeps items apart.
#include "io/synth_room.hpp"

#include "base/classes.hpp"

#include <algorithm>
#include <cmath>

namespace semap::io::synth {

bool RoomGenerator::run() {
  Rng& r = b_.rng();
  const float w = r.uniform(options_.min_width, options_.max_width);
  const float d = r.uniform(options_.min_width, std::min(options_.max_width, w + 0.5f));
  const float h = r.uniform(options_.min_height, options_.max_height);
  room_.size = {w, d, h};
  walls_ = {Wall{{w, 0, 0}, {-1, 0, 0}, {0, 1, 0}, w}, Wall{{w, d, 0}, {0, -1, 0}, {-1, 0, 0}, d},
            Wall{{0, d, 0}, {1, 0, 0}, {0, -1, 0}, w}, Wall{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, d}};
  openings_.assign(4, {});
  wall_items_.assign(4, {});

  plan_windows();
  shell();
  lights();
  bool complete = table_with_chairs();  // first, while the middle of the room is free
  complete &= place_against_wall([this](int wi, float s) { return bed(wi, s); }, 2.2f, 2.0f);
  complete &= place_against_wall([this](int wi, float s) { return sofa(wi, s); }, 2.4f, 1.0f);
  complete &= place_against_wall([this](int wi, float s) { return tv_stand(wi, s); }, 1.6f, 0.5f);
  complete &= place_against_wall([this](int wi, float s) { return bookshelf(wi, s); }, 1.2f, 0.35f);
  const int cabinets = r.integer(1, 3);
  for (int i = 0; i < cabinets; ++i) place_against_wall([this](int wi, float s) { return cabinet(wi, s); }, 1.2f, 0.6f);
  if (r.chance(0.5f)) place_against_wall([this](int wi, float s) { return bookshelf(wi, s); }, 1.2f, 0.35f);
  if (r.chance(0.5f)) place_against_wall([this](int wi, float s) { return desk(wi, s); }, 1.4f, 1.2f);
  if (r.chance(0.4f)) place_against_wall([this](int wi, float s) { return armchair(wi, s); }, 1.0f, 0.9f);
  const int paintings = r.integer(1, 3);
  bool any_painting = false;
  for (int i = 0; i < paintings; ++i) any_painting |= painting();
  const int floor_things = r.integer(1, 4);
  for (int i = 0; i < floor_things; ++i) floor_object();
  return complete && any_painting;
}

Footprint RoomGenerator::wall_footprint(const Wall& w, float s0, float s1, float depth, float height) const {
  const glm::vec3 a = w.at(s0, 0.0f, 0.0f), c = w.at(s1, depth, 0.0f);
  return {{std::min(a.x, c.x), std::min(a.y, c.y)}, {std::max(a.x, c.x), std::max(a.y, c.y)}, height};
}

bool RoomGenerator::free(const Footprint& f, float margin) const {
  if (f.lo.x < -1e-3f || f.lo.y < -1e-3f || f.hi.x > room_.size.x + 1e-3f || f.hi.y > room_.size.y + 1e-3f) return false;
  for (const Footprint& o : footprints_)
    if (f.lo.x < o.hi.x + margin && o.lo.x < f.hi.x + margin && f.lo.y < o.hi.y + margin && o.lo.y < f.hi.y + margin)
      return false;
  return true;
}

bool RoomGenerator::blocks_window(int wi, float s0, float s1, float height) const {
  for (const Opening& o : openings_[wi])
    if (s0 < o.s1 + 0.05f && o.s0 - 0.05f < s1 && height > o.z0 - 0.05f) return true;
  return false;
}

bool RoomGenerator::claim(int wi, float s0, float s1, float depth, float height) {
  const Wall& w = walls_[wi];
  if (s1 > w.length - 0.02f) return false;
  const Footprint f = wall_footprint(w, s0, s1, depth, height);
  if (!free(f) || blocks_window(wi, s0, s1, height)) return false;
  footprints_.push_back(f);
  wall_items_[wi].push_back({s0, s1, 0.0f, height});
  b_.obstacle({f.lo, 0.0f}, {f.hi, height});
  return true;
}

}  // namespace semap::io::synth

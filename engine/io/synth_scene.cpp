#include "io/synth_scene.hpp"

#include "base/classes.hpp"
#include "io/synth_random.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace semap::io::synth {

namespace {

constexpr float pi = 3.14159265f;
const glm::vec3 up{0.0f, 0.0f, 1.0f};

glm::vec3 hsv(float h, float s, float v) {
  h = h - std::floor(h);
  const float c = v * s, x = c * (1.0f - std::abs(std::fmod(h * 6.0f, 2.0f) - 1.0f)), m = v - c;
  glm::vec3 rgb;
  switch (int(h * 6.0f) % 6) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  return rgb + glm::vec3(m);
}

// One wall of the room, seen from inside: s runs along it, n into the room, z up.
struct Wall {
  glm::vec3 start, dir, inward;
  float length;
  glm::vec3 at(float s, float n, float z) const { return start + s * dir + n * inward + z * up; }
  float yaw() const { return std::atan2(inward.y, inward.x) - 0.5f * pi; }  // object front (+y local) faces in
};

struct Opening {
  float s0, s1, z0, z1;
};

// Footprint of a placed item on the floor plan, for overlap checks.
struct Footprint {
  glm::vec2 lo, hi;
  float height;
};

class Builder {
public:
  Builder(Room& room, std::uint64_t seed) : room_(room), rng_(seed) {}

  Rng& rng() { return rng_; }
  std::uint16_t instance() { return next_instance_++; }

  std::uint16_t material(Material m) {
    m.seed = std::uint32_t(rng_.next());
    room_.materials.push_back(m);
    return std::uint16_t(room_.materials.size() - 1);
  }

  void quad(glm::vec3 o, glm::vec3 u, glm::vec3 v, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat,
            bool no_depth = false) {
    Face f;
    f.corners[0] = o, f.corners[1] = o + u, f.corners[2] = o + u + v, f.corners[3] = o + v;
    f.count = 4;
    f.normal = glm::normalize(glm::cross(u, v));
    f.origin = o, f.u_axis = glm::normalize(u), f.v_axis = glm::normalize(v);
    f.cls = cls, f.instance = inst, f.material = mat, f.no_depth = no_depth;
    room_.faces.push_back(f);
  }

  // Box from its centre, half extents in its own frame (x, y horizontal, z up) and a yaw.
  void box(glm::vec3 c, glm::vec3 h, float yaw, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat,
           bool bottom = false) {
    const glm::vec3 ex{std::cos(yaw), std::sin(yaw), 0.0f}, ey{-std::sin(yaw), std::cos(yaw), 0.0f}, ez = up;
    const glm::vec3 x = h.x * ex, y = h.y * ey, z = h.z * ez;
    quad(c + x - y - z, 2.0f * y, 2.0f * z, cls, inst, mat);
    quad(c - x + y - z, -2.0f * y, 2.0f * z, cls, inst, mat);
    quad(c + y + x - z, -2.0f * x, 2.0f * z, cls, inst, mat);
    quad(c - y - x - z, 2.0f * x, 2.0f * z, cls, inst, mat);
    quad(c + z - x - y, 2.0f * x, 2.0f * y, cls, inst, mat);
    if (bottom) quad(c - z - x + y, 2.0f * x, -2.0f * y, cls, inst, mat);
  }

  // Upright prism with 8 sides standing on `base`.
  void cylinder(glm::vec3 base, float r, float height, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat) {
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

  void obstacle(glm::vec3 lo, glm::vec3 hi) { room_.obstacles.push_back({lo, hi}); }

private:
  Room& room_;
  Rng rng_;
  std::uint16_t next_instance_ = 1;
};

// Per-class appearance distributions. They overlap on purpose (white furniture on white walls,
// wooden tables and wooden floors, fabric chairs like sofas) so that colour alone does not
// decide the class.
struct Palette {
  Rng& r;

  Material wall() {
    Material m;
    m.pattern = r.chance(0.25f) ? Pattern::stripes : Pattern::plain;
    m.base = hsv(r.uniform(), r.uniform(0.0f, 0.28f), r.uniform(0.55f, 0.95f));
    m.second = m.base * r.uniform(0.85f, 0.97f);
    m.scale = m.pattern == Pattern::stripes ? r.uniform(4.0f, 12.0f) : r.uniform(1.0f, 4.0f);
    m.contrast = r.uniform(0.03f, 0.09f);
    return m;
  }
  Material wood() {
    Material m;
    m.pattern = Pattern::wood;
    m.base = hsv(r.uniform(0.03f, 0.11f), r.uniform(0.35f, 0.7f), r.uniform(0.25f, 0.75f));
    m.second = m.base * r.uniform(0.6f, 0.85f);
    m.scale = r.uniform(8.0f, 25.0f);
    m.contrast = r.uniform(0.2f, 0.5f);
    m.gloss = r.uniform(0.0f, 0.25f);
    return m;
  }
  Material painted() {
    Material m;
    m.pattern = Pattern::grain;
    const float k = r.uniform();
    if (k < 0.35f) m.base = hsv(r.uniform(), r.uniform(0.0f, 0.1f), r.uniform(0.75f, 0.95f));       // white
    else if (k < 0.55f) m.base = hsv(r.uniform(), r.uniform(0.0f, 0.1f), r.uniform(0.08f, 0.35f));  // dark
    else m.base = hsv(r.uniform(), r.uniform(0.1f, 0.6f), r.uniform(0.3f, 0.85f));
    m.second = m.base * 0.9f;
    m.scale = r.uniform(20.0f, 60.0f);
    m.contrast = r.uniform(0.02f, 0.08f);
    m.gloss = r.uniform(0.05f, 0.4f);
    return m;
  }
  Material fabric(float s_lo = 0.05f, float s_hi = 0.7f, float v_lo = 0.2f, float v_hi = 0.85f) {
    Material m;
    m.pattern = Pattern::fabric;
    m.base = hsv(r.uniform(), r.uniform(s_lo, s_hi), r.uniform(v_lo, v_hi));
    m.second = r.chance(0.3f) ? hsv(r.uniform(), r.uniform(0.1f, 0.6f), r.uniform(0.3f, 0.9f)) : m.base * 0.8f;
    m.scale = r.uniform(30.0f, 90.0f);
    m.contrast = r.uniform(0.05f, 0.2f);
    return m;
  }
  Material furniture() { return r.chance(0.5f) ? wood() : painted(); }
  Material floor() {
    const float k = r.uniform();
    if (k < 0.5f) {
      Material m = wood();
      m.scale = r.uniform(4.0f, 10.0f);
      return m;
    }
    Material m;
    if (k < 0.75f) {
      m.pattern = Pattern::tiles;
      m.base = hsv(r.uniform(0.0f, 0.15f), r.uniform(0.0f, 0.3f), r.uniform(0.35f, 0.9f));
      m.second = m.base * r.uniform(0.5f, 0.8f);
      m.scale = 1.0f / r.uniform(0.3f, 0.6f);
      m.gloss = r.uniform(0.1f, 0.4f);
    } else {
      m.pattern = Pattern::carpet;
      m.base = hsv(r.uniform(), r.uniform(0.05f, 0.5f), r.uniform(0.15f, 0.6f));
      m.second = m.base * 0.7f;
      m.scale = r.uniform(40.0f, 100.0f);
    }
    m.contrast = r.uniform(0.1f, 0.3f);
    return m;
  }
  Material ceiling() {
    Material m;
    m.pattern = Pattern::plain;
    m.base = hsv(r.uniform(), r.uniform(0.0f, 0.08f), r.uniform(0.75f, 0.95f));
    m.second = m.base * 0.95f;
    m.scale = r.uniform(1.0f, 3.0f);
    m.contrast = 0.04f;
    return m;
  }
  Material vivid() {  // books, clutter
    Material m;
    m.pattern = r.chance(0.5f) ? Pattern::grain : Pattern::plain;
    m.base = hsv(r.uniform(), r.uniform(0.2f, 0.95f), r.uniform(0.15f, 0.95f));
    m.second = hsv(r.uniform(), r.uniform(0.0f, 0.9f), r.uniform(0.2f, 0.95f));
    m.scale = r.uniform(5.0f, 40.0f);
    m.contrast = r.uniform(0.05f, 0.3f);
    m.gloss = r.uniform(0.0f, 0.5f);
    return m;
  }
  Material picture() {
    Material m;
    m.pattern = Pattern::picture;
    m.base = hsv(r.uniform(), r.uniform(0.2f, 0.9f), r.uniform(0.3f, 0.95f));
    m.second = hsv(r.uniform(), r.uniform(0.2f, 0.9f), r.uniform(0.1f, 0.8f));
    m.scale = r.uniform(1.5f, 6.0f);
    m.contrast = r.uniform(0.4f, 1.0f);
    m.gloss = r.uniform(0.0f, 0.2f);
    return m;
  }
  Material screen(bool on) {
    Material m;
    if (on) {
      m = picture();
      m.emissive = 1.0f;
    } else {
      m.pattern = Pattern::screen;
      m.base = glm::vec3(r.uniform(0.01f, 0.05f));
      m.second = glm::vec3(r.uniform(0.08f, 0.18f));
      m.gloss = 0.6f;
    }
    m.depth_dropout = r.uniform(0.1f, 0.4f);
    return m;
  }
  Material outdoors() {
    Material m;
    m.pattern = Pattern::outdoors;
    m.base = hsv(r.uniform(0.52f, 0.62f), r.uniform(0.1f, 0.5f), r.uniform(0.8f, 1.0f));  // sky
    m.second = hsv(r.uniform(0.2f, 0.4f), r.uniform(0.2f, 0.6f), r.uniform(0.2f, 0.55f));  // trees / houses
    m.scale = r.uniform(1.0f, 3.0f);
    m.contrast = r.uniform(0.3f, 0.9f);
    m.emissive = 1.0f;
    return m;
  }
};

class RoomGenerator {
public:
  RoomGenerator(Room& room, std::uint64_t seed, const RoomOptions& options)
      : room_(room), b_(room, seed), pal_{b_.rng()}, options_(options) {}

  // Builds the room; false when one of the 13 classes could not be placed (then the caller
  // tries again with another seed).
  bool run() {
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

private:
  // ---- shell ----------------------------------------------------------------------------
  void plan_windows() {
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

  void shell() {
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

  float s_height() const { return room_.size.z; }

  void skirting(const Wall& w, int wi) {
    if (!skirting_mat_) skirting_mat_ = b_.material(pal_.painted());
    const float hgt = 0.08f;
    float s = 0.0f;
    (void)wi;
    b_.quad(w.at(s, 0.012f, 0.0f), w.length * w.dir, hgt * up, cls::wall, b_.instance(), *skirting_mat_);
  }

  void window(const Wall& w, const Opening& o, std::uint16_t wall_inst, std::uint16_t wall_mat, std::uint16_t frame_mat) {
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

  void lights() {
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

  // ---- placement ------------------------------------------------------------------------
  // Tries random positions along random walls; `make` builds the item at (wall, s) and returns
  // its footprint, or nothing when it does not fit there.
  template <typename Make>
  bool place_against_wall(Make make, float max_width, float depth) {
    Rng& r = b_.rng();
    for (int attempt = 0; attempt < 40; ++attempt) {
      const int wi = r.integer(0, 3);
      const Wall& w = walls_[wi];
      const float s = r.uniform(0.05f, std::max(0.06f, w.length - max_width - 0.05f));
      (void)depth;
      pending_wall_ = wi;
      if (make(wi, s)) return true;
    }
    return false;
  }

  // Footprint of a wall-aligned item: s in [s0, s1] along the wall, depth from the wall.
  Footprint wall_footprint(const Wall& w, float s0, float s1, float depth, float height) const {
    const glm::vec3 a = w.at(s0, 0.0f, 0.0f), c = w.at(s1, depth, 0.0f);
    return {{std::min(a.x, c.x), std::min(a.y, c.y)}, {std::max(a.x, c.x), std::max(a.y, c.y)}, height};
  }

  bool free(const Footprint& f, float margin = 0.05f) const {
    if (f.lo.x < -1e-3f || f.lo.y < -1e-3f || f.hi.x > room_.size.x + 1e-3f || f.hi.y > room_.size.y + 1e-3f) return false;
    for (const Footprint& o : footprints_)
      if (f.lo.x < o.hi.x + margin && o.lo.x < f.hi.x + margin && f.lo.y < o.hi.y + margin && o.lo.y < f.hi.y + margin)
        return false;
    return true;
  }

  // Does an item of this height at [s0, s1] on wall wi cover a window? Low items may stand under one.
  bool blocks_window(int wi, float s0, float s1, float height) const {
    for (const Opening& o : openings_[wi])
      if (s0 < o.s1 + 0.05f && o.s0 - 0.05f < s1 && height > o.z0 - 0.05f) return true;
    return false;
  }

  bool claim(int wi, float s0, float s1, float depth, float height) {
    const Wall& w = walls_[wi];
    if (s1 > w.length - 0.02f) return false;
    const Footprint f = wall_footprint(w, s0, s1, depth, height);
    if (!free(f) || blocks_window(wi, s0, s1, height)) return false;
    footprints_.push_back(f);
    wall_items_[wi].push_back({s0, s1, 0.0f, height});
    b_.obstacle({f.lo, 0.0f}, {f.hi, height});
    return true;
  }

  // ---- furniture ------------------------------------------------------------------------
  bool bed(int wi, float s) {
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

  void lamp(glm::vec3 base) {
    Rng& r = b_.rng();
    const std::uint16_t inst = b_.instance();
    b_.cylinder(base, 0.07f, 0.02f, cls::objects, inst, b_.material(pal_.painted()));
    b_.cylinder(base + glm::vec3(0, 0, 0.02f), 0.012f, 0.25f, cls::objects, inst, b_.material(pal_.painted()));
    Material shade = pal_.fabric(0.0f, 0.4f, 0.6f, 0.95f);
    shade.emissive = 0.3f;
    b_.cylinder(base + glm::vec3(0, 0, 0.22f), r.uniform(0.1f, 0.15f), 0.18f, cls::objects, inst, b_.material(shade));
  }

  bool sofa(int wi, float s) {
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

  // A desk against the wall with a chair pulled up to it, and things on it.
  bool desk(int wi, float s) {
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

  bool armchair(int wi, float s) {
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

  bool tv_stand(int wi, float s) {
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

  bool bookshelf(int wi, float s) {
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

  // Books standing on a shelf from s0 to s1 at height z, with gaps and the odd object.
  void fill_shelf(const Wall& w, float s0, float s1, float z, float clearance, float depth) {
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

  bool cabinet(int wi, float s) {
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

  // A small object (box, cylinder, or a stack of books) standing at `base`.
  void clutter_on(glm::vec3 base, float max_size, float yaw) {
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

  bool table_with_chairs() {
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

  void books_on(glm::vec3 base) {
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

  // A chair at `p` facing along yaw (the direction from the chair towards its front).
  void chair(glm::vec3 p, float yaw, std::uint16_t mat) {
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

  bool painting() {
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

  void floor_object() {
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

  Room& room_;
  Builder b_;
  Palette pal_;
  RoomOptions options_;
  std::array<Wall, 4> walls_{};
  std::vector<std::vector<Opening>> openings_;
  std::vector<std::vector<Opening>> wall_items_;  // s range and height of wall-mounted or standing items
  std::vector<Footprint> footprints_;
  std::optional<std::uint16_t> skirting_mat_;
  int pending_wall_ = 0;
};

}  // namespace

Room generate_room(std::uint64_t seed, const RoomOptions& options) {
  // A crowded draw may leave no space for some class: draw again from a derived seed, so every
  // room has all 13 classes. The last draw is kept whatever it holds.
  for (std::uint64_t attempt = 0;; ++attempt) {
    Room room;
    room.seed = seed;
    const bool complete = RoomGenerator(room, attempt == 0 ? seed : hash(seed, 0xa77e, attempt), options).run();
    if (complete || attempt == 50) return room;
  }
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

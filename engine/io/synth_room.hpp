// The room generator behind generate_room (synth_scene.hpp): one object per draw, holding the
// room being built, its random stream and the floor plan placed so far. Its steps are spread
// over synth_room*.cpp by what they build; the order of their random draws is what makes a
// seed's room, so a change in any of them changes every room after it.
#pragma once

#include "io/synth_geometry.hpp"
#include "io/synth_palette.hpp"
#include "io/synth_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace semap::io::synth {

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

class RoomGenerator {
public:
  RoomGenerator(Room& room, std::uint64_t seed, const RoomOptions& options)
      : room_(room), b_(room, seed), pal_{b_.rng()}, options_(options) {}

  // Builds the room; false when one of the 13 classes could not be placed (then the caller
  // tries again with another seed).
  bool run();

private:
  // ---- shell (synth_room_shell.cpp) ----------------------------------------------------
  void plan_windows();
  void shell();
  float s_height() const { return room_.size.z; }
  void skirting(const Wall& w, int wi);
  void window(const Wall& w, const Opening& o, std::uint16_t wall_inst, std::uint16_t wall_mat, std::uint16_t frame_mat);
  void lights();

  // ---- placement (synth_room.cpp) -------------------------------------------------------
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
  Footprint wall_footprint(const Wall& w, float s0, float s1, float depth, float height) const;
  bool free(const Footprint& f, float margin = 0.05f) const;
  // Does an item of this height at [s0, s1] on wall wi cover a window? Low items may stand under one.
  bool blocks_window(int wi, float s0, float s1, float height) const;
  bool claim(int wi, float s0, float s1, float depth, float height);

  // ---- furniture (synth_room_furniture.cpp) --------------------------------------------
  bool bed(int wi, float s);
  void lamp(glm::vec3 base);
  bool sofa(int wi, float s);
  // A desk against the wall with a chair pulled up to it, and things on it.
  bool desk(int wi, float s);
  bool armchair(int wi, float s);
  bool tv_stand(int wi, float s);
  bool bookshelf(int wi, float s);
  // Books standing on a shelf from s0 to s1 at height z, with gaps and the odd object.
  void fill_shelf(const Wall& w, float s0, float s1, float z, float clearance, float depth);
  bool cabinet(int wi, float s);
  bool table_with_chairs();
  // A chair at `p` facing along yaw (the direction from the chair towards its front).
  void chair(glm::vec3 p, float yaw, std::uint16_t mat);

  // ---- small things (synth_room_objects.cpp) -------------------------------------------
  // A small object (box, cylinder, or a stack of books) standing at `base`.
  void clutter_on(glm::vec3 base, float max_size, float yaw);
  void books_on(glm::vec3 base);
  bool painting();
  void floor_object();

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

}  // namespace semap::io::synth

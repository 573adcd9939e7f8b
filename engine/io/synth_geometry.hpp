// Geometry primitives of the synthetic rooms: quads, boxes and upright prisms appended to a Room
// as faces carrying a class, an instance and a material, and the numbering of those instances
// and materials.
#pragma once

#include "io/synth_random.hpp"
#include "io/synth_scene.hpp"

#include <cstdint>

namespace semap::io::synth {

constexpr float pi = 3.14159265f;
inline const glm::vec3 up{0.0f, 0.0f, 1.0f};

class Builder {
public:
  Builder(Room& room, std::uint64_t seed) : room_(room), rng_(seed) {}

  Rng& rng() { return rng_; }
  std::uint16_t instance() { return next_instance_++; }

  // Adds `m` to the room's materials (with a seed of its own for its pattern) and returns its index.
  std::uint16_t material(Material m);

  void quad(glm::vec3 o, glm::vec3 u, glm::vec3 v, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat,
            bool no_depth = false);

  // Box from its centre, half extents in its own frame (x, y horizontal, z up) and a yaw.
  void box(glm::vec3 c, glm::vec3 h, float yaw, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat,
           bool bottom = false);

  // Upright prism with 8 sides standing on `base`.
  void cylinder(glm::vec3 base, float r, float height, std::uint8_t cls, std::uint16_t inst, std::uint16_t mat);

  void obstacle(glm::vec3 lo, glm::vec3 hi) { room_.obstacles.push_back({lo, hi}); }

private:
  Room& room_;
  Rng rng_;
  std::uint16_t next_instance_ = 1;
};

}  // namespace semap::io::synth

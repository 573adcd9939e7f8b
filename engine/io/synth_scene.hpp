// Procedural indoor rooms: walls with windows set into them, floor, ceiling and the furniture
// and clutter of the 13 classes (DESIGN.md), as planar polygons with a class, an instance and a
// material each. World frame: z up, floor at z = 0, the room spans [0, size.x] x [0, size.y].
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace semap::io::synth {

enum class Pattern : std::uint8_t { plain, wood, fabric, tiles, stripes, picture, screen, outdoors, carpet, grain };

struct Material {
  Pattern pattern = Pattern::plain;
  glm::vec3 base{0.5f}, second{0.4f};  // linear RGB in [0, 1]
  float scale = 1.0f;          // pattern frequency (cycles per metre)
  float contrast = 0.1f;
  float gloss = 0.0f;          // specular weight
  float depth_dropout = 0.0f;  // probability of no depth reading (dark, shiny surfaces)
  float emissive = 0.0f;       // 1 = not lit (screens showing a picture, the outdoors)
  std::uint32_t seed = 0;
};

// A planar convex polygon (3..8 corners, counter-clockwise seen from the side its normal points to).
struct Face {
  std::array<glm::vec3, 8> corners{};
  int count = 0;
  glm::vec3 normal{0.0f};
  glm::vec3 origin{0.0f}, u_axis{0.0f}, v_axis{0.0f};  // texture frame on the plane, metres
  std::uint8_t cls = 0;
  std::uint16_t instance = 0;
  std::uint16_t material = 0;
  bool no_depth = false;  // the sensor returns nothing here (window glass)
};

struct Light {
  glm::vec3 position{0.0f};
  glm::vec3 colour{1.0f};
};

// A region the camera must keep out of (tall furniture), as an axis-aligned box.
struct Obstacle {
  glm::vec3 lo, hi;
};

struct Room {
  glm::vec3 size{4.0f, 4.0f, 2.6f};
  std::vector<Face> faces;
  std::vector<Material> materials;
  std::vector<Light> lights;
  glm::vec3 ambient{0.3f};
  std::vector<Obstacle> obstacles;
  std::uint64_t seed = 0;
};

struct RoomOptions {
  float min_width = 3.6f, max_width = 5.6f;  // floor extents, metres
  float min_height = 2.4f, max_height = 3.0f;
};

Room generate_room(std::uint64_t seed, const RoomOptions& options = {});

// Point-to-polygon distance (for ground-truth checks).
float distance_to_face(const Face& f, glm::vec3 p);

}  // namespace semap::io::synth

// The 14 semantic classes (0 = unknown + NYUv2's 13-class set) and the paper's palette (DESIGN.md).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace semap {

inline constexpr int class_count = 14;

namespace cls {  // cls::floor etc., kept out of the way of std::floor
enum : std::uint8_t {
  unknown = 0, bed, books, ceiling, chair, floor, furniture, objects, painting, sofa, table, tv, wall, window
};
}  // namespace cls

inline constexpr std::array<std::string_view, class_count> class_names{
    "unknown", "bed",  "books",    "ceiling", "chair", "floor", "furniture",
    "objects", "painting", "sofa", "table",   "tv",    "wall",  "window"};

struct Rgb8 {
  std::uint8_t r, g, b;
};
inline constexpr std::array<Rgb8, class_count> class_colours{{{0, 0, 0},       {17, 128, 128},  {247, 53, 58},
                                                             {101, 27, 201},  {52, 62, 246},   {230, 230, 237},
                                                             {252, 71, 38},   {252, 32, 128},  {51, 54, 148},
                                                             {221, 180, 143}, {65, 248, 68},   {254, 213, 48},
                                                             {150, 150, 150}, {45, 255, 254}}};

}  // namespace semap

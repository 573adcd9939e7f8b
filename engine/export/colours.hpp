// Colours of the map's pictures and point clouds: the class palette of DESIGN.md (base/classes.hpp)
// and a hashed colour per segment label, so that neighbouring labels rarely look alike and a
// label keeps its colour from run to run.
#pragma once

#include "base/classes.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace semap::exporter {

// The palette colour of a class id; ids outside the palette are shown as unknown (black).
Rgb8 class_colour(std::uint32_t class_id);
// A bright colour derived from a hash of the label; `none` (no label) is dark grey.
Rgb8 label_colour(std::uint32_t label, std::uint32_t none = 0xFFFFFFFFu);

// Per-pixel images as RGB bytes (3 per pixel, the input's order).
std::vector<std::uint8_t> colourise_classes(std::span<const std::uint8_t> classes);
std::vector<std::uint8_t> colourise_labels(std::span<const std::uint32_t> labels, std::uint32_t none = 0xFFFFFFFFu);

}  // namespace semap::exporter

// Pictures made for people: a class legend under a labelled picture, panels side by side with
// titles, nearest-neighbour enlargement. RGB bytes, row-major, as everywhere in export/.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace semap::exporter {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel
};

struct Panel {
  std::string title;
  RgbImage image;
};

// The picture with a band under it that names every class (1..13) beside its palette colour,
// wrapped into as many rows as the picture's width needs.
RgbImage with_class_legend(const RgbImage& picture);
// Panels of one height side by side, each under a bar with its title.
RgbImage side_by_side(std::span<const Panel> panels);
// Each pixel as a factor × factor block.
RgbImage enlarged(const RgbImage& image, int factor);

void write_rgb_png(const std::filesystem::path& file, const RgbImage& image);

}  // namespace semap::exporter

#include "export/colours.hpp"

namespace semap::exporter {
namespace {

// A 32-bit integer finaliser (MurmurHash3's fmix32): every input bit affects every output bit.
std::uint32_t mix(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

}  // namespace

Rgb8 class_colour(std::uint32_t class_id) {
  return class_id < class_colours.size() ? class_colours[class_id] : class_colours[0];
}

Rgb8 label_colour(std::uint32_t label, std::uint32_t none) {
  if (label == none) return {40, 40, 40};
  const std::uint32_t h = mix(label + 1u);
  // Each channel in [64, 255] so that no label is mistaken for the empty background.
  const auto channel = [](std::uint32_t bits) { return static_cast<std::uint8_t>(64u + (bits & 0xFFu) * 191u / 255u); };
  return {channel(h), channel(h >> 8), channel(h >> 16)};
}

std::vector<std::uint8_t> colourise_classes(std::span<const std::uint8_t> classes) {
  std::vector<std::uint8_t> rgb(classes.size() * 3);
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const Rgb8 c = class_colour(classes[i]);
    rgb[3 * i] = c.r, rgb[3 * i + 1] = c.g, rgb[3 * i + 2] = c.b;
  }
  return rgb;
}

std::vector<std::uint8_t> colourise_labels(std::span<const std::uint32_t> labels, std::uint32_t none) {
  std::vector<std::uint8_t> rgb(labels.size() * 3);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const Rgb8 c = label_colour(labels[i], none);
    rgb[3 * i] = c.r, rgb[3 * i + 1] = c.g, rgb[3 * i + 2] = c.b;
  }
  return rgb;
}

}  // namespace semap::exporter

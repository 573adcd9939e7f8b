#pragma once

#include <cstddef>
#include <cstdint>

namespace semap {

struct ImageSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t pixels() const { return std::size_t{width} * height; }
  ImageSize half() const { return {width / 2, height / 2}; }
  bool operator==(const ImageSize&) const = default;
};

}  // namespace semap

// Rendered views as PNG files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

namespace semap::exporter {

// rgb: 3 bytes per pixel, row-major, width × height.
void write_rgb_png(const std::filesystem::path& file, std::span<const std::uint8_t> rgb, int width, int height);

}  // namespace semap::exporter

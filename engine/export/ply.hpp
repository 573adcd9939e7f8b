// The surfel map as a binary little-endian PLY point cloud: position, normal, colour (uchar),
// radius and confidence per surfel; MeshLab and Open3D read the standard vertex properties.
#pragma once

#include "slam/surfel_map.hpp"

#include <filesystem>
#include <span>

namespace semap::exporter {

// Writes the surfels with confidence ≥ min_conf; returns how many were written.
std::size_t write_surfel_ply(const std::filesystem::path& file, std::span<const slam::Surfel> surfels,
                             float min_conf = 0.0f);

}  // namespace semap::exporter

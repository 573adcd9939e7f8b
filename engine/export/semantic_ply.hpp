// The labelled surfel map as binary little-endian PLY point clouds (MeshLab, CloudCompare and
// Open3D read the standard x/y/z, nx/ny/nz and red/green/blue properties and keep the others as
// scalar fields). Per surfel: position, normal, colour, segment label (int, -1 for none), class
// (uchar, 0 unknown), class confidence (float: the class's probability), radius and surfel
// confidence. The semantic map is coloured by class (the DESIGN.md palette), the segment map by
// a hashed colour per label; both hold the same fields.
#pragma once

#include "slam/surfel_map.hpp"

#include <filesystem>
#include <span>

namespace semap::exporter {

struct LabelledSurfels {
  std::span<const slam::Surfel> surfels;
  std::span<const std::uint32_t> labels;    // per surfel, resolved through merges; none = 0xFFFFFFFF
  std::span<const std::uint8_t> classes;    // per surfel
  std::span<const float> class_confidence;  // per surfel
};

enum class PlyColouring { by_class, by_label };

// Writes every surfel; throws naming the file when it cannot be written or the spans differ in size.
void write_labelled_ply(const std::filesystem::path& file, const LabelledSurfels& map, PlyColouring colouring);

}  // namespace semap::exporter

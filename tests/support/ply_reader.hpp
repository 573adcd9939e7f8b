// A minimal reader of semap's binary little-endian PLY files for tests: the header's vertex
// count and properties, and each vertex's properties as doubles.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace semap::test {

struct PlyFile {
  std::string format;
  std::size_t vertices = 0;
  std::vector<std::pair<std::string, std::string>> properties;  // type, name
  std::size_t header_bytes = 0, record_bytes = 0, file_bytes = 0;
  std::vector<std::map<std::string, double>> rows;  // the first `max_rows` vertices
};

// Throws std::runtime_error for anything it does not understand.
PlyFile read_ply(const std::filesystem::path& file, std::size_t max_rows = 1000);

}  // namespace semap::test

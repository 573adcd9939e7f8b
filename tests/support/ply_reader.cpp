#include "support/ply_reader.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace semap::test {
namespace {

std::size_t type_size(const std::string& t) {
  if (t == "uchar" || t == "char" || t == "uint8" || t == "int8") return 1;
  if (t == "ushort" || t == "short") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double") return 8;
  throw std::runtime_error("PLY: unknown property type " + t);
}

double decode(const std::string& t, const char* p) {
  if (t == "uchar" || t == "uint8") return double(*reinterpret_cast<const std::uint8_t*>(p));
  std::int32_t i;
  std::uint32_t u;
  float f;
  if (t == "int" || t == "int32") return std::memcpy(&i, p, 4), double(i);
  if (t == "uint" || t == "uint32") return std::memcpy(&u, p, 4), double(u);
  if (t == "float" || t == "float32") return std::memcpy(&f, p, 4), double(f);
  throw std::runtime_error("PLY: cannot decode " + t);
}

}  // namespace

PlyFile read_ply(const std::filesystem::path& file, std::size_t max_rows) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  PlyFile ply;
  std::string line;
  std::getline(in, line);
  if (line != "ply") throw std::runtime_error(file.string() + ": no 'ply' magic");
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") words >> ply.format;
    else if (key == "element") {
      std::string name;
      words >> name >> ply.vertices;
      if (name != "vertex") throw std::runtime_error("PLY: unexpected element " + name);
    } else if (key == "property") {
      std::string type, name;
      words >> type >> name;
      ply.properties.emplace_back(type, name);
      ply.record_bytes += type_size(type);
    }
  }
  if (line != "end_header") throw std::runtime_error(file.string() + ": no end_header");
  ply.header_bytes = std::size_t(in.tellg());
  ply.file_bytes = std::filesystem::file_size(file);
  std::vector<char> record(ply.record_bytes);
  for (std::size_t v = 0; v < std::min(ply.vertices, max_rows); ++v) {
    if (!in.read(record.data(), std::streamsize(record.size()))) throw std::runtime_error("PLY: body too short");
    std::map<std::string, double> row;
    std::size_t offset = 0;
    for (const auto& [type, name] : ply.properties) {
      row[name] = decode(type, record.data() + offset);
      offset += type_size(type);
    }
    ply.rows.push_back(std::move(row));
  }
  return ply;
}

}  // namespace semap::test

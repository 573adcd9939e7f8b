#include "support/data.hpp"

#include <cstdlib>

namespace semap::test {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("SEMAP_DATA"); env && *env) return env;
  if (const char* src = std::getenv("SEMAP_SOURCE_DIR"); src && *src)
    return std::filesystem::path(src) / ".." / "shared" / "data";
  return std::filesystem::path("..") / "shared" / "data";
}

bool have_data(std::string_view sub) {
  std::error_code ec;  // an unreadable folder counts as missing, not as a crash
  return std::filesystem::exists(data_dir() / sub, ec);
}

bool data_required() {
  const char* v = std::getenv("SEMAP_REQUIRE_DATA");
  return v && *v && std::string_view(v) != "0";
}

std::string missing_data(std::string_view sub) {
  std::error_code ec;
  const auto dir = std::filesystem::weakly_canonical(data_dir(), ec);
  return "real RGB-D data not found: " + (dir / sub).string() +
         " (set SEMAP_DATA, or place ../shared/data beside the project)" +
         (data_required() ? "; SEMAP_REQUIRE_DATA is set, so this is a failure, not a skip" : "");
}

}  // namespace semap::test

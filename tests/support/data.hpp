// The real RGB-D data the tests read (../shared/data beside the project, or $SEMAP_DATA), and the
// one way a test leaves when a piece of it is missing. A developer without the data gets a skip;
// CI sets SEMAP_REQUIRE_DATA=1, because it always has ../shared beside the clone and a skip there
// would only hide a moved folder or a broken path.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace semap::test {

// Where the data is looked for: $SEMAP_DATA, else ../shared/data beside $SEMAP_SOURCE_DIR (set
// by ctest), else ../shared/data from the working directory. The folder may not exist.
std::filesystem::path data_dir();
// Whether `sub` (a path inside the data folder) exists.
bool have_data(std::string_view sub);
// SEMAP_REQUIRE_DATA is set to anything but "" or "0": missing data fails the test.
bool data_required();
// What a test that lacks `sub` reports: where it looked and how to point it elsewhere.
std::string missing_data(std::string_view sub);

}  // namespace semap::test

// In a test body: leaves the test unless data_dir() / sub exists, as a skip or, under
// SEMAP_REQUIRE_DATA=1, as a failure.
#define SEMAP_NEEDS_DATA(sub)                                                                \
  do {                                                                                       \
    if (!::semap::test::have_data(sub)) {                                                    \
      if (::semap::test::data_required()) FAIL() << ::semap::test::missing_data(sub);        \
      GTEST_SKIP() << ::semap::test::missing_data(sub);                                      \
    }                                                                                        \
  } while (false)

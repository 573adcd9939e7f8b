// The two choices a SurfelMap test runs its kernels under, for the parametrised surfel tests: the
// splat (one pass with 64-bit atomics where the device has them, or two passes) and the reads
// (texel views, or the storage buffers of devices whose views are small).
#pragma once

#include "slam/surfel_map.hpp"
#include "support/gpu_fixture.hpp"

#include <gtest/gtest.h>

#include <string>
#include <tuple>

namespace semap::slam {

class SurfelMapWaysTest : public test::GpuTest, public ::testing::WithParamInterface<std::tuple<bool, bool>> {
protected:
  static SurfelMapConfig param_config() {
    SurfelMapConfig c;
    c.int64_atomics = std::get<0>(GetParam());
    c.texel_reads = std::get<1>(GetParam());
    return c;
  }
};

// The instance's name: `one_pass` or `two_pass` for the splat, then Texels or Storage.
inline std::string surfel_map_ways_name(const ::testing::TestParamInfo<std::tuple<bool, bool>>& info,
                                        const char* one_pass, const char* two_pass) {
  return std::string(std::get<0>(info.param) ? one_pass : two_pass) + (std::get<1>(info.param) ? "Texels" : "Storage");
}

}  // namespace semap::slam

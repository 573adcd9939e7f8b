// The roofline table of `semap bench --roofline`: per kernel of a frame its bytes and flops
// (gpu/dispatch_profile.hpp), the rates it reached, and how far it is from this device's
// ceilings, both measured in the same run: the copy bandwidth of a compute shader and the best
// matrix product of the project's convolution kernel.
#pragma once

#include "gpu/context.hpp"
#include "gpu/dispatch_profile.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace semap::cli {

struct DevicePeaks {
  // Each the best of its repetitions (on a shared machine the others measure the load).
  double copy_gb_s = 0;        // the copy ceiling: the better of the two below
  double copy_storage_gb_s = 0;  // bytes read + written per second by gpu/copy over 64 MiB (storage reads)
  double copy_texels_gb_s = 0;   // the same by gpu/copy_texels (reads through a texel view; 0 where none fits)
  double matmul_gflop_s = 0;   // the best of a few blockings of a 256×256 · 256×4096 product
  std::string matmul_blocking;
};

DevicePeaks measure_peaks(gpu::Context& ctx, int repetitions = 5);
// Each ceiling of `a` and `b` at its better value (peaks measured before and after the frames).
DevicePeaks better_peaks(const DevicePeaks& a, const DevicePeaks& b);

// Per kernel: time at the roofline = max(bytes / copy bandwidth, flops / matmul rate); the
// fraction of the roofline = that time / the measured time.
struct RooflineRow {
  gpu::KernelProfile k;
  double gb_s = 0, gflop_s = 0;
  double bandwidth_ratio = 0, compute_ratio = 0, roofline_fraction = 0;
  const char* bound = "memory";
};
std::vector<RooflineRow> roofline(const std::vector<gpu::KernelProfile>& kernels, const DevicePeaks& peaks);

std::string roofline_table(const std::vector<RooflineRow>& rows, const DevicePeaks& peaks, std::size_t frames);
nlohmann::json roofline_json(const std::vector<RooflineRow>& rows, const DevicePeaks& peaks, std::size_t frames);

}  // namespace semap::cli

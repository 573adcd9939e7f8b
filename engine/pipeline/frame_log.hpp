// A per-frame log of a run, one CSV row per processed frame: whether the frame was tracked, the
// map's surfels and the label table's labels, semap's device memory and the process's resident
// host memory, and the frame's wall time. What a long run is judged by (is memory bounded?);
// tools/plots/plot_long_run.py draws it.
#pragma once

#include "pipeline/pipeline.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>

namespace semap::pipeline {

// Resident set size of this process in bytes (Linux: /proc/self/statm; 0 where unknown).
std::uint64_t resident_host_bytes();

class FrameLog {
public:
  // Creates (truncates) the file and writes the header; throws naming the file when it cannot.
  explicit FrameLog(const std::filesystem::path& file);
  // One row after `report`'s frame went through `pipeline`; device_bytes: gpu::Context::allocated_bytes().
  void add(Pipeline& pipeline, const FrameReport& report, std::uint64_t device_bytes);

private:
  std::filesystem::path file_;
  std::ofstream out_;
};

}  // namespace semap::pipeline

// Options of the SLAM benchmark programs as typed configuration: the SLAM's own SlamConfig, how
// the sequences are read, and what bench_slam measures and prints. They come from the command
// line and from a --config file (JSON or `key = value` lines, the reader `semap run --config`
// uses); Google Benchmark's own --benchmark_* flags are left for it.
#pragma once

#include "sequences.hpp"
#include "slam/dense_slam.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace semap::cli {
class Args;
}

namespace semap::bench {

// Open3D's RGB-D odometry beside ours (on), left out (off), or alone (only: a quick look at the
// reference without the minutes our loop takes on lavapipe).
enum class Open3dMode { on, off, only };

struct SlamBenchOptions {
  std::size_t frames = 0;  // 0: each sequence's default
  std::optional<std::filesystem::path> json;
  std::optional<std::filesystem::path> trajectories;  // SEQ.est.txt and SEQ.gt.txt (TUM format) per sequence
  Open3dMode open3d = Open3dMode::on;
  bool agreement = true;            // depth agreement of the trajectories (depth_agreement.hpp)
  std::size_t gt_map_frames = 0;    // the first N frames fused at the ground-truth poses
  bool model_check = false;         // per frame: model depth against the input depth, on stderr
  bool gt_motion_guess = false;     // a probe: tracking starts from the ground truth's motion
  bool verbose = false;             // per frame: tracking result and pose errors, on stderr
  std::uint64_t room_seed = 101;    // the synthetic room of slam/synth-room (the reserved rooms: 7001-7010)
  SequenceOptions sequence;
  slam::SlamConfig slam;
};

// The program's arguments split in two: Google Benchmark's (argv[0] and every --benchmark_*
// flag, for benchmark::Initialize) and ours (the rest, for cli::Args).
struct SplitArguments {
  std::vector<char*> benchmark;
  std::vector<std::string> ours;
};
SplitArguments split_arguments(int argc, char** argv);

// Declares and reads --config, then the options of TUM-layout sequences (all SLAM benchmark
// programs; bench_slam adds --no-noise for its synthetic sequence).
SequenceOptions read_sequence_options(cli::Args& args);
// The SlamConfig fields worth exploring, each defaulting to the SLAM's own default.
slam::SlamConfig read_slam_config(cli::Args& args);
// Everything bench_slam takes (including the two above).
SlamBenchOptions read_slam_bench_options(cli::Args& args);

}  // namespace semap::bench

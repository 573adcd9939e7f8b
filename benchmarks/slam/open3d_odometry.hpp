// Open3D's RGB-D odometry (hybrid photometric + geometric term) chained frame to frame, the
// reference the SLAM benchmark compares the dense SLAM loop with. Only built when CMake found
// Open3D (SEMAP_BENCH_OPEN3D); this header stays free of Open3D so slam_bench.cpp does not pay
// for its headers.
#pragma once

#include "export/trajectory.hpp"
#include "sequences.hpp"

#include <cstddef>

namespace semap::bench {

struct Open3dOdometry {
  exporter::Trajectory estimate;      // camera-to-world, starting at frame 0's ground truth
  exporter::Trajectory ground_truth;  // the frames that have one, read on the same pass
  std::size_t pairs = 0;              // frame pairs registered (frames - 1)
  std::size_t failures = 0;           // pairs where Open3D reported no solution
  double ms_per_frame = 0;            // mean per pair: RGBDImage construction + odometry, no disk reads
  int threads = 0;                    // OpenMP threads Open3D ran with (OMP_NUM_THREADS)
};

// `verbose`: one line per pair on stderr.
Open3dOdometry open3d_odometry(const Sequence& seq, bool verbose = false);

}  // namespace semap::bench

// Timing helpers shared by the benchmark programs. Beside Google Benchmark's wall-clock time each
// device benchmark reports gpu_ms (timestamps around the recorded work) and cpu_ms (CPU time of
// the whole process, lavapipe's worker threads included): on this shared 2-core machine the
// wall-clock swings with the other load, the CPU a stage consumes is the steadier figure.
#pragma once

#include "gpu/command_stream.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

namespace semap::bench {

inline double process_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

// Every iteration records `record(stream)` as the timed stage "work", submits and waits.
template <typename Record>
void run_timed(benchmark::State& state, gpu::CommandStream& s, Record record) {
  double gpu_ms = 0;
  const double cpu_start = process_cpu_ms();
  for (auto _ : state) {
    s.begin();
    s.begin_stage("work");
    record(s);
    s.end_stage();
    s.submit();
    s.wait();
    for (const auto& t : s.timings()) gpu_ms += t.ms;
  }
  state.counters["gpu_ms"] = benchmark::Counter(gpu_ms, benchmark::Counter::kAvgIterations);
  state.counters["cpu_ms"] = benchmark::Counter(process_cpu_ms() - cpu_start, benchmark::Counter::kAvgIterations);
}

}  // namespace semap::bench

// Frame sources and synthetic scenes: rendering speed of `semap synth` (one thread, and the
// whole writer with PNG encoding on all threads), room generation, and reading real folders.
#include "io/frame_source.hpp"
#include "io/synth_source.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

namespace {

using namespace semap::io;

SynthOptions options(bool noise) {
  SynthOptions o;
  o.seed = 1;
  o.render.sensor_noise = noise;
  return o;
}

// One frame at 320x240 on one thread: rasterise, shade, sensor models.
void BM_SynthRender(benchmark::State& state) {
  const SyntheticSource src(options(state.range(0) != 0));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(src.render_frame(i++ % 300));
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) ? "with sensor noise" : "noise-free");
}
BENCHMARK(BM_SynthRender)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RoomGeneration(benchmark::State& state) {
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(semap::io::synth::generate_room(seed++));
  state.counters["rooms/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RoomGeneration)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole writer: 60 frames rendered and written as PNG (rgb, depth, labels) on all threads.
void BM_WriteSequence(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "semap_bench_io_sequence";
  SynthOptions o = options(true);
  o.frames = 60;
  for (auto _ : state) write_sequence(dir, o);
  std::filesystem::remove_all(dir);
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations() * o.frames), benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(std::thread::hardware_concurrency()) + " threads");
}
BENCHMARK(BM_WriteSequence)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Reading 7scenes-a (640x480 JPEG + PNG, halved to 320x240) when the data is present.
void BM_ReadSevenScenes(benchmark::State& state) {
  std::filesystem::path data = std::getenv("SEMAP_DATA") ? std::getenv("SEMAP_DATA") : "../shared/data";
  if (!std::filesystem::exists(data / "7scenes-a")) {
    state.SkipWithError("7scenes-a not found (set SEMAP_DATA)");
    return;
  }
  std::size_t frames = 0;
  for (auto _ : state) {
    SourceOptions so;
    so.max_frames = 50;
    auto src = open_source(data / "7scenes-a", so);
    while (auto f = src->next()) benchmark::DoNotOptimize(f->depth.data), ++frames;
  }
  state.counters["frames/s"] = benchmark::Counter(double(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReadSevenScenes)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();

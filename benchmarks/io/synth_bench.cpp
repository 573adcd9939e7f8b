// Frame sources and synthetic scenes: rendering speed of `semap synth` (one thread, and the
// whole writer with PNG encoding on all threads), room generation, and reading real folders.
#include "io/frame_source.hpp"
#include "io/synth_raycast.hpp"
#include "io/synth_source.hpp"
#include "options/environment.hpp"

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

// The geometry pass alone (depth + face per pixel) as a brute-force ray cast on the Vulkan
// device: submit + wait per frame, 320x240, every triangle tested at every pixel.
void BM_SynthRaycastDevice(benchmark::State& state) {
  semap::gpu::Context ctx{semap::cli::default_context_config()};
  const SyntheticSource src(options(false));
  const auto triangles = semap::io::synth::triangulate(src.room());
  semap::gpu::TypedBuffer<semap::shader::SynthTriangle> tri(ctx, triangles.size(), "triangles");
  semap::gpu::TypedBuffer<float> depth(ctx, 320 * 240, "depth");
  semap::gpu::TypedBuffer<std::int32_t> face(ctx, 320 * 240, "face");
  tri.upload(triangles);
  const semap::io::synth::SynthRaycast kernel(ctx);
  semap::gpu::CommandStream s(ctx);
  std::size_t i = 0;
  for (auto _ : state) {
    s.begin();
    kernel.record(s, tri, depth, face,
                  semap::io::synth::raycast_params(src.intrinsics(), src.pose_at(i++ % 300), std::uint32_t(triangles.size())));
    s.submit();
    s.wait();
  }
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(ctx.info().name + ", " + std::to_string(triangles.size()) + " triangles");
}
BENCHMARK(BM_SynthRaycastDevice)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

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

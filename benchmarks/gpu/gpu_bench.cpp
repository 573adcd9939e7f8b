// The Vulkan core on the chosen device against plain C++ loops on the same data:
// the generic reduction, vertex + normal maps, buffer copies (compute shader vs
// vkCmdCopyBuffer) and the cost of one tiny dispatch. Run:
//   build/benchmarks/bench_gpu --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "gpu/command_stream.hpp"
#include "gpu/reduce.hpp"
#include "slam/normal_map.hpp"
#include "slam/vertex_map.hpp"
#include "bench_timing.hpp"

#include "bench_context.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <random>

namespace {

using namespace semap;

using bench::context;

std::vector<float> random_floats(std::size_t n) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

using bench::run_timed;

constexpr std::uint32_t kIcpRow = 29;  // 21 + 6 + residual + count: the ICP normal equations

void BM_ReduceGpu(benchmark::State& state) {
  auto& ctx = context();
  const auto rows = static_cast<std::uint32_t>(state.range(0));
  const auto data = random_floats(std::size_t{rows} * kIcpRow);
  gpu::TypedBuffer<float> in(ctx, data.size(), "rows"), out(ctx, kIcpRow, "sums");
  in.upload(data);
  gpu::Reduce reduce(ctx, kIcpRow);
  gpu::CommandStream s(ctx);
  run_timed(state, s, [&](auto& st) { reduce.record(st, in, rows, out); });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * data.size() * 4);
}
BENCHMARK(BM_ReduceGpu)->Arg(320 * 240)->Arg(640 * 480)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReduceCpu(benchmark::State& state) {
  const auto rows = static_cast<std::uint32_t>(state.range(0));
  const auto data = random_floats(std::size_t{rows} * kIcpRow);
  for (auto _ : state) benchmark::DoNotOptimize(gpu::reduce_cpu(data, kIcpRow, rows));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * data.size() * 4);
}
BENCHMARK(BM_ReduceCpu)->Arg(320 * 240)->Arg(640 * 480)->Unit(benchmark::kMillisecond)->UseRealTime();

std::vector<float> plane_depth(ImageSize size) {
  std::vector<float> d(size.pixels());
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) d[std::size_t{y} * size.width + x] = 1.0f + 0.002f * x + 0.001f * y;
  return d;
}

void BM_VertexNormalGpu(benchmark::State& state) {
  auto& ctx = context();
  const ImageSize size{static_cast<std::uint32_t>(state.range(0)), static_cast<std::uint32_t>(state.range(1))};
  const glm::vec4 k{0.8f * size.width, 0.8f * size.width, size.width / 2.0f, size.height / 2.0f};
  gpu::TypedBuffer<float> depth(ctx, size.pixels(), "depth");
  gpu::TypedBuffer<glm::vec4> v(ctx, size.pixels(), "vertices"), n(ctx, size.pixels(), "normals");
  depth.upload(plane_depth(size));
  slam::VertexMap vm(ctx);
  slam::NormalMap nm(ctx);
  gpu::CommandStream s(ctx);
  run_timed(state, s, [&](auto& st) {
    vm.record(st, depth, v, size, k);
    nm.record(st, v, n, size);
  });
}
BENCHMARK(BM_VertexNormalGpu)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VertexNormalCpu(benchmark::State& state) {
  const ImageSize size{static_cast<std::uint32_t>(state.range(0)), static_cast<std::uint32_t>(state.range(1))};
  const glm::vec4 k{0.8f * size.width, 0.8f * size.width, size.width / 2.0f, size.height / 2.0f};
  const auto d = plane_depth(size);
  for (auto _ : state) {
    auto v = slam::vertex_map_cpu(d, size, k);
    benchmark::DoNotOptimize(slam::normal_map_cpu(v, size));
  }
}
BENCHMARK(BM_VertexNormalCpu)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

struct CopyPush {
  std::uint32_t count;
};

constexpr std::size_t kCopyBytes = 64u << 20;

// Bytes processed = bytes copied (each is read once and written once). Arg 1: the source read
// through a uniform texel buffer (gpu/copy_texels) instead of a storage buffer.
void BM_CopyCompute(benchmark::State& state) {
  auto& ctx = context();
  const bool texels = state.range(0) != 0;
  gpu::Buffer a(ctx, kCopyBytes, "a"), b(ctx, kCopyBytes, "b");
  a.fill_bytes(1);
  gpu::TypedKernel<CopyPush> copy(ctx, texels ? gpu::KernelId(kernels::gpu_copy_texels) : gpu::KernelId(kernels::gpu_copy),
                                  gpu::linear_workgroup(ctx));
  const auto n = static_cast<std::uint32_t>(kCopyBytes / 16);
  if (texels && n > ctx.limits().maxTexelBufferElements) {
    state.SkipWithError("the device's texel buffers hold fewer than 4M texels");
    return;
  }
  // Rows of 4096 groups (gpu/copy's 2-D grid): the count exceeds maxComputeWorkGroupCount[0].
  const std::uint32_t per_row = 4096 * copy.workgroup().x;
  const gpu::Groups groups{4096, (n + per_row - 1) / per_row, 1};
  const gpu::BufferUse source = texels ? gpu::reads_texels(a, VK_FORMAT_R32G32B32A32_UINT) : gpu::reads(a);
  gpu::CommandStream s(ctx);
  run_timed(state, s, [&](auto& st) { st.dispatch(copy, {source, gpu::writes(b)}, CopyPush{n}, groups); });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kCopyBytes));
}
BENCHMARK(BM_CopyCompute)->ArgName("texels")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CopyTransfer(benchmark::State& state) {
  auto& ctx = context();
  gpu::Buffer a(ctx, kCopyBytes, "a"), b(ctx, kCopyBytes, "b");
  a.fill_bytes(1);
  gpu::CommandStream s(ctx);
  run_timed(state, s, [&](auto& st) { st.copy(a, b); });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kCopyBytes));
}
BENCHMARK(BM_CopyTransfer)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CopyHostMemcpy(benchmark::State& state) {
  std::vector<char> a(kCopyBytes, 1), b(kCopyBytes);
  for (auto _ : state) {
    std::memcpy(b.data(), a.data(), kCopyBytes);
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kCopyBytes));
}
BENCHMARK(BM_CopyHostMemcpy)->Unit(benchmark::kMillisecond)->UseRealTime();

// range(0) tiny dispatches in one command buffer, each depending on the previous one
// (ping-pong between two 16-byte buffers, so every dispatch is behind a barrier as in a
// real chain of stages). Reported: µs per dispatch.
void BM_DispatchOverhead(benchmark::State& state) {
  auto& ctx = context();
  gpu::Buffer a(ctx, 16, "a"), b(ctx, 16, "b");
  gpu::TypedKernel<CopyPush> copy(ctx, kernels::gpu_copy, gpu::linear_workgroup(ctx));
  gpu::CommandStream s(ctx);
  const auto n = state.range(0);
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    s.begin();
    for (std::int64_t i = 0; i < n; ++i) {
      if (i % 2) s.dispatch(copy, {gpu::reads(b), gpu::writes(a)}, CopyPush{1}, {1, 1, 1});
      else s.dispatch(copy, {gpu::reads(a), gpu::writes(b)}, CopyPush{1}, {1, 1, 1});
    }
    s.submit();
    s.wait();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["us_per_dispatch"] = 1e6 * seconds / static_cast<double>(state.iterations() * n);
}
BENCHMARK(BM_DispatchOverhead)->Arg(1)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

// The Low-Res Net engine on the chosen Vulkan device: GFLOP/s of the convolution kernel per
// register blocking, of the best matrix product (the same kernel as a 1×1 convolution over a
// 1×N image: an implicit GEMM), and forward milliseconds of the Low-Res Net at 320×240 with
// OpenCV dnn (CPU) on the same ONNX bytes in the same run. The network is the shipped
// engine/cnn/models/lowres_net.onnx when it exists, else the "small" architecture of
// tools/train/lowres_net.py rebuilt here with random weights. Run:
//   build/benchmarks/bench_cnn --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include "cnn/layers.hpp"
#include "cnn/network.hpp"
#include "cnn/onnx_model.hpp"
#include "onnx_builder.hpp"

#include "bench_context.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

namespace {

using namespace semap;

using bench::context;

std::vector<float> random_floats(std::size_t n, std::uint32_t seed = 42) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

const std::string& network_onnx() {
  static const std::string bytes = [] {
    const auto path = std::filesystem::path(SEMAP_BENCH_SOURCE_DIR) / "engine/cnn/models/lowres_net.onnx";
    if (std::filesystem::exists(path)) {
      std::fprintf(stderr, "network: %s\n", path.c_str());
      std::ifstream f(path, std::ios::binary);
      return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    }
    std::fprintf(stderr, "network: tools/train 'small' architecture, random weights (no shipped model)\n");
    return test::lowres_net_onnx(24, {32, 64, 128}, {1, 1, 2});
  }();
  return bytes;
}

cnn::Model network_model() {
  const auto& b = network_onnx();
  return cnn::parse_onnx(std::as_bytes(std::span(b.data(), b.size())));
}

// lavapipe finishes compiling a pipeline on its first dispatch: one untimed run first.
template <typename Record>
void warm_up(gpu::CommandStream& s, Record record) {
  s.begin();
  record();
  s.submit();
  s.wait();
}

// tools/train's "large" variant (for GPUs), random weights.
const std::string& large_onnx() {
  static const std::string bytes = test::lowres_net_onnx(64, {64, 128, 256}, {2, 2, 3});
  return bytes;
}
cnn::Model large_model() {
  const auto& b = large_onnx();
  return cnn::parse_onnx(std::as_bytes(std::span(b.data(), b.size())));
}

// One convolution layer: args = channels, height, width, kernel, stride, pixels per invocation,
// channel groups per invocation (×4 channels; broadcast: ×subgroup size), kernel (0 direct,
// 1 broadcast, 2 uniform), input channels (0: as the output), vec4 row loads.
void BM_Conv(benchmark::State& state) {
  auto& ctx = context();
  const auto ch = static_cast<std::uint32_t>(state.range(0));
  const auto in_c = state.range(8) ? static_cast<std::uint32_t>(state.range(8)) : ch;
  const auto k = static_cast<std::uint32_t>(state.range(3)), stride = static_cast<std::uint32_t>(state.range(4));
  const cnn::TensorShape in{in_c, static_cast<std::uint32_t>(state.range(1)), static_cast<std::uint32_t>(state.range(2))};
  const cnn::TensorShape out{ch, cnn::conv_out_size(in.h, k, stride, k / 2), cnn::conv_out_size(in.w, k, stride, k / 2)};
  cnn::Layer l;
  l.name = "bench";
  l.kernel = k, l.stride = stride, l.pad = k / 2, l.relu = true;
  l.inputs = {0};
  l.weights = random_floats(std::size_t{ch} * in_c * k * k, 1);
  l.bias = random_floats(ch, 2);
  const auto sub = ctx.info().subgroup_size;
  const auto kind = static_cast<cnn::ConvKernel>(state.range(7));
  cnn::ConvBlocking blocking{kind, static_cast<std::uint32_t>(state.range(5)),
                             static_cast<std::uint32_t>(state.range(6)) * (kind == cnn::ConvKernel::broadcast ? sub : 4u),
                             gpu::linear_workgroup(ctx).x, state.range(9) != 0};
  cnn::Conv2d conv(ctx, l, in, out, blocking);
  gpu::TypedBuffer<float> x(ctx, in.count(), "x"), y(ctx, out.count(), "y");
  x.upload(random_floats(in.count()));
  gpu::CommandStream s(ctx);
  double gpu_ms = 0;
  warm_up(s, [&] { conv.record(s, cnn::whole(x), cnn::whole(y)); });
  for (auto _ : state) {
    s.begin();
    s.begin_stage("conv");
    conv.record(s, cnn::whole(x), cnn::whole(y));
    s.end_stage();
    s.submit();
    s.wait();
    for (const auto& t : s.timings()) gpu_ms += t.ms;
  }
  const double flops = 2.0 * double(out.count()) * in_c * k * k;
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["gpu_ms"] = benchmark::Counter(gpu_ms, benchmark::Counter::kAvgIterations);
}
// 3×3 at the Low-Res Net's 1/4, 1/8, 1/16 stages; the 7×7 stride-2 stem is measured in the network.
BENCHMARK(BM_Conv)
    ->ArgNames({"ch", "h", "w", "k", "s", "px", "grp", "kind", "in", "v4"})
    ->Args({24, 240, 320, 7, 2, 8, 2, 0, 3, 1})
    ->Args({24, 240, 320, 7, 2, 8, 6, 0, 3, 1})
    ->Args({24, 240, 320, 7, 2, 8, 2, 2, 3, 1})
    ->Args({24, 240, 320, 7, 2, 8, 6, 2, 3, 1})
    ->Args({24, 240, 320, 7, 2, 8, 6, 2, 3, 0})
    ->Args({24, 240, 320, 7, 2, 4, 6, 2, 3, 1})
    ->Args({24, 240, 320, 7, 2, 16, 2, 2, 3, 1})
    ->Args({64, 30, 40, 3, 1, 4, 2, 0, 0, 1})
    ->Args({64, 30, 40, 3, 1, 8, 2, 0, 0, 1})
    ->Args({64, 30, 40, 3, 1, 4, 2, 2, 0, 1})
    ->Args({64, 30, 40, 3, 1, 4, 2, 2, 0, 0})
    ->Args({64, 30, 40, 3, 1, 8, 2, 2, 0, 1})
    ->Args({64, 30, 40, 3, 1, 8, 2, 2, 0, 0})
    ->Args({64, 30, 40, 3, 1, 8, 4, 2, 0, 1})
    ->Args({64, 30, 40, 3, 1, 8, 4, 2, 0, 0})
    ->Args({32, 60, 80, 3, 1, 8, 2, 2, 0, 1})
    ->Args({32, 60, 80, 3, 1, 8, 2, 2, 0, 0})
    ->Args({128, 15, 20, 3, 1, 8, 2, 2, 0, 1})
    ->Args({128, 15, 20, 3, 1, 8, 2, 2, 0, 0})
    ->Args({64, 30, 40, 3, 1, 4, 2, 1, 0, 1})
    ->Args({64, 30, 40, 3, 1, 8, 2, 1, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One 3×3 stride-1 layer by Winograd F(m×m, 3×3) (cnn/winograd_*: input transform, the
// products, output transform): args = channels, height, width, m, tiles per invocation, input
// channels (0: as the output), tiles through uniform buffers (cnn/winograd_gemm_uniform) where they fit. GFLOP/s counts the direct convolution's multiply-adds (what the
// layer computes), so it compares with BM_Conv of the same shape.
void BM_Winograd(benchmark::State& state) {
  auto& ctx = context();
  const auto ch = static_cast<std::uint32_t>(state.range(0));
  const auto in_c = state.range(5) ? static_cast<std::uint32_t>(state.range(5)) : ch;
  const cnn::TensorShape in{in_c, static_cast<std::uint32_t>(state.range(1)), static_cast<std::uint32_t>(state.range(2))};
  const cnn::TensorShape out{ch, in.h, in.w};
  cnn::Layer l;
  l.name = "bench";
  l.kernel = 3, l.stride = 1, l.pad = 1, l.relu = true;
  l.inputs = {0};
  l.weights = random_floats(std::size_t{ch} * in_c * 9, 1);
  l.bias = random_floats(ch, 2);
  cnn::WinogradConv conv(ctx, l, in, out,
                         {static_cast<std::uint32_t>(state.range(3)), static_cast<std::uint32_t>(state.range(4)),
                          state.range(6) != 0});
  gpu::TypedBuffer<float> x(ctx, in.count(), "x"), y(ctx, out.count(), "y");
  gpu::Buffer scratch(ctx, conv.scratch_bytes(), "scratch");
  x.upload(random_floats(in.count()));
  gpu::CommandStream s(ctx);
  warm_up(s, [&] { conv.record(s, cnn::whole(x), cnn::whole(y), {}, cnn::whole(scratch)); });
  gpu::DispatchProfile profile;  // ms of each of the three kernels, printed per layer
  ctx.set_dispatch_profile(&profile);
  for (auto _ : state) {
    s.begin();
    conv.record(s, cnn::whole(x), cnn::whole(y), {}, cnn::whole(scratch));
    s.submit();
    s.wait();
    profile.end_frame();
  }
  ctx.set_dispatch_profile(nullptr);
  for (const auto& k : profile.kernels())
    std::fprintf(stderr, "  %-22s %3.0f dispatches %7.2f ms %6.2f GFLOP/s\n", k.kernel.c_str(), k.dispatches, k.ms,
                 k.flops / k.ms * 1e-6);
  const double flops = 2.0 * double(out.count()) * in_c * 9;
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["dispatches"] = conv.gemm_dispatches() + 2;
}
// The Low-Res Net's 3×3 stride-1 shapes (stage 1/4, 1/8, 1/16), both tile sizes.
BENCHMARK(BM_Winograd)
    ->ArgNames({"ch", "h", "w", "m", "tiles", "in", "ut"})
    ->Args({32, 60, 80, 2, 8, 0, 1})
    ->Args({32, 60, 80, 4, 8, 0, 0})
    ->Args({32, 60, 80, 4, 8, 0, 1})
    ->Args({32, 60, 80, 4, 16, 0, 1})
    ->Args({64, 30, 40, 2, 8, 0, 1})
    ->Args({64, 30, 40, 4, 8, 0, 0})
    ->Args({64, 30, 40, 4, 8, 0, 1})
    ->Args({64, 30, 40, 4, 16, 0, 1})
    ->Args({128, 15, 20, 2, 8, 0, 1})
    ->Args({128, 15, 20, 4, 8, 0, 0})
    ->Args({128, 15, 20, 4, 8, 0, 1})
    ->Args({128, 15, 20, 4, 16, 0, 1})
    ->Args({128, 15, 20, 4, 4, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Matrix product C[M][N] = A[M][K]·B[K][N] as a 1×1 convolution of a K-channel 1×N image
// to M channels. args = M, N, K, pixels, channel groups, broadcast kernel (as BM_Conv).
void BM_Matmul(benchmark::State& state) {
  auto& ctx = context();
  const auto m = static_cast<std::uint32_t>(state.range(0)), n = static_cast<std::uint32_t>(state.range(1)),
             kdim = static_cast<std::uint32_t>(state.range(2));
  const cnn::TensorShape in{kdim, 1, n}, out{m, 1, n};
  cnn::Layer l;
  l.name = "matmul";
  l.kernel = 1, l.stride = 1, l.pad = 0;
  l.inputs = {0};
  l.weights = random_floats(std::size_t{m} * kdim, 1);
  l.bias.assign(m, 0.0f);
  const auto sub = ctx.info().subgroup_size;
  const auto kind = static_cast<cnn::ConvKernel>(state.range(5));
  cnn::Conv2d gemm(ctx, l, in, out,
                   {kind, static_cast<std::uint32_t>(state.range(3)),
                    static_cast<std::uint32_t>(state.range(4)) * (kind == cnn::ConvKernel::broadcast ? sub : 4u),
                    gpu::linear_workgroup(ctx).x});
  gpu::TypedBuffer<float> b(ctx, in.count(), "B"), c(ctx, out.count(), "C");
  b.upload(random_floats(in.count()));
  gpu::CommandStream s(ctx);
  warm_up(s, [&] { gemm.record(s, cnn::whole(b), cnn::whole(c)); });
  for (auto _ : state) {
    s.begin();
    gemm.record(s, cnn::whole(b), cnn::whole(c));
    s.submit();
    s.wait();
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * m * n * kdim * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Matmul)
    ->ArgNames({"M", "N", "K", "px", "grp", "kind"})
    ->Args({256, 4096, 256, 8, 4, 0})
    ->Args({256, 4096, 256, 8, 2, 2})
    ->Args({256, 4096, 256, 8, 4, 2})
    ->Args({256, 4096, 256, 16, 2, 2})
    ->Args({256, 4096, 256, 4, 2, 1})
    ->Args({256, 4096, 256, 8, 2, 1})
    ->Args({256, 4096, 256, 16, 2, 1})
    ->Args({256, 4096, 256, 8, 4, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Forward pass of the Low-Res Net at 320×240 from 8-bit RGB (normalisation kernel included),
// one submission per frame, wall time per frame; GFLOP/s of the whole network. texels: the
// activations through uniform texel buffers (1, the default) or storage buffers (0).
void BM_LowResNetVulkan(benchmark::State& state) {
  auto& ctx = context();
  const cnn::Model model = state.range(2) ? large_model() : network_model();
  cnn::Network net(ctx, model,
                   {.timed_layers = state.range(0) != 0,
                    .half_weights = state.range(1) != 0,
                    .winograd_tile = static_cast<std::uint32_t>(state.range(3)),
                    .texel_buffers = state.range(4) != 0});
  std::vector<std::uint8_t> rgb(std::size_t{320} * 240 * 3);
  std::mt19937 rng(1);
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng());
  net.rgb8().write(std::as_bytes(std::span(rgb)));
  gpu::CommandStream s(ctx, 0, 64);
  std::map<std::string, double> stage_ms;
  warm_up(s, [&] { net.record_from_rgb8(s); });
  for (auto _ : state) {
    s.begin();
    net.record_from_rgb8(s);
    s.submit();
    s.wait();
    for (const auto& t : s.timings()) stage_ms[t.name] += t.ms;
  }
  state.counters["GFLOP/s"] = benchmark::Counter(model.flops() * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MFLOP"] = model.flops() * 1e-6;
  state.counters["arena_MiB"] = double(net.arena_bytes() + net.scratch_bytes()) / (1 << 20);
  if (state.range(0) != 0) {
    std::vector<std::pair<double, std::string>> top;
    for (const auto& [name, ms] : stage_ms) top.emplace_back(ms / double(state.iterations()), name);
    std::sort(top.rbegin(), top.rend());
    for (std::size_t i = 0; i < top.size(); ++i)
      std::fprintf(stderr, "  %-40s %7.2f ms\n", top[i].second.c_str(), top[i].first);
  }
}
BENCHMARK(BM_LowResNetVulkan)
    ->ArgNames({"per_layer_timing", "fp16_weights", "large", "winograd", "texels"})
    ->Args({0, 0, 0, 4, 1})
    ->Args({0, 0, 0, 4, 0})
    ->Args({0, 0, 0, 2, 1})
    ->Args({0, 0, 0, 0, 1})
    ->Args({0, 1, 0, 4, 1})
    ->Args({1, 0, 0, 4, 1})
    ->Args({1, 0, 0, 4, 0})
    ->Args({1, 0, 0, 0, 1})
    ->Args({0, 0, 1, 4, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// OpenCV dnn on the CPU, same ONNX bytes, same input size (its default thread pool).
void BM_LowResNetOpenCvDnn(benchmark::State& state) {
  const auto& onnx = state.range(0) ? large_onnx() : network_onnx();
  cv::dnn::Net net = cv::dnn::readNetFromONNX(onnx.data(), onnx.size());
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const auto x = random_floats(3 * 240 * 320);
  const int dims[4] = {1, 3, 240, 320};
  cv::Mat blob(4, dims, CV_32F, const_cast<float*>(x.data()));
  net.setInput(blob);
  net.forward();  // warm-up: OpenCV allocates and fuses layers on the first forward
  for (auto _ : state) {
    net.setInput(blob);
    cv::Mat out = net.forward();
    benchmark::DoNotOptimize(out.data);
  }
  state.counters["threads"] = cv::getNumThreads();
}
BENCHMARK(BM_LowResNetOpenCvDnn)->ArgName("large")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

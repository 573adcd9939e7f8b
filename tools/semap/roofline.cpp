#include "semap/roofline.hpp"

#include "cnn/conv2d.hpp"
#include "gpu/command_stream.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace semap::cli {
namespace {

struct CopyPush {
  std::uint32_t count;
};

// Least GPU ms of `record` over the repetitions, after one untimed run: a ceiling is the best
// the device reached (on a shared machine the others are the load's).
template <typename Record>
double timed_ms(gpu::Context& ctx, int repetitions, Record record) {
  gpu::CommandStream s(ctx, 0, 4);
  std::vector<double> ms;
  for (int i = 0; i <= repetitions; ++i) {
    s.begin();
    s.begin_stage("probe");
    record(s);
    s.end_stage();
    s.submit();
    s.wait();
    if (i > 0 && !s.timings().empty()) ms.push_back(s.timings().front().ms);
  }
  return ms.empty() ? 0.0 : *std::min_element(ms.begin(), ms.end());
}

double ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

}  // namespace

DevicePeaks measure_peaks(gpu::Context& ctx, int repetitions) {
  gpu::DispatchProfile* const attached = ctx.dispatch_profile();
  ctx.set_dispatch_profile(nullptr);  // the probes are not part of a frame
  DevicePeaks peaks;
  {
    constexpr std::size_t bytes = 64u << 20;
    gpu::Buffer a(ctx, bytes, "peak copy source"), b(ctx, bytes, "peak copy destination");
    a.fill_bytes(1);
    const auto n = static_cast<std::uint32_t>(bytes / 16);
    // The copy both ways the kernels read: through storage buffers and, where a view spans the
    // source, through a texel view (on llvmpipe about 3× faster: the storage copy alone made a
    // texel-reading kernel look faster than the device's ceiling).
    auto copy_gb_s = [&](gpu::KernelId id, bool texels) {
      gpu::TypedKernel<CopyPush> copy(ctx, id, gpu::linear_workgroup(ctx));
      const std::uint32_t per_row = 4096 * copy.workgroup().x;  // gpu/copy's 2-D grid of groups
      const gpu::Groups groups{4096, (n + per_row - 1) / per_row, 1};
      const gpu::BufferUse src = texels ? gpu::reads_texels(a, VK_FORMAT_R32G32B32A32_UINT) : gpu::reads(a);
      const double ms = timed_ms(ctx, repetitions, [&](gpu::CommandStream& s) {
        s.dispatch(copy, {src, gpu::writes(b)}, CopyPush{n}, groups);
      });
      return ms > 0 ? 2.0 * double(bytes) / (ms * 1e6) : 0.0;
    };
    peaks.copy_storage_gb_s = copy_gb_s(kernels::gpu_copy, false);
    if (gpu::texels_fit(ctx, VK_FORMAT_R32G32B32A32_UINT, bytes))
      peaks.copy_texels_gb_s = copy_gb_s(kernels::gpu_copy_texels, true);
    peaks.copy_gb_s = std::max(peaks.copy_storage_gb_s, peaks.copy_texels_gb_s);
  }
  {
    // C[M][N] = A[M][K] · B[K][N] as a 1×1 convolution of a K-channel 1×N image to M channels.
    constexpr std::uint32_t m = 256, n = 4096, kd = 256;
    const cnn::TensorShape in{kd, 1, n}, out{m, 1, n};
    cnn::Layer l;
    l.name = "peak matmul";
    l.kernel = 1, l.stride = 1, l.pad = 0;
    l.inputs = {0};
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    l.weights.resize(std::size_t{m} * kd);
    for (auto& w : l.weights) w = u(rng);
    l.bias.assign(m, 0.0f);
    std::vector<float> input(in.count());
    for (auto& v : input) v = u(rng);
    gpu::TypedBuffer<float> bm(ctx, in.count(), "peak matmul B"), cm(ctx, out.count(), "peak matmul C");
    bm.upload(input);
    std::vector<cnn::ConvBlocking> candidates{cnn::choose_blocking(ctx, 1, 1, out, kd)};
    for (const std::uint32_t px : {8u, 16u})
      for (const std::uint32_t ch : {8u, 16u}) {
        cnn::ConvBlocking b = candidates.front();
        b.pixels = px, b.channels = ch;
        candidates.push_back(b);
      }
    for (const auto& b : candidates) {
      if (b.kernel == cnn::ConvKernel::uniform &&
          std::size_t{kd} * b.channels * 4 > ctx.limits().maxUniformBufferRange)
        continue;
      cnn::Conv2d gemm(ctx, l, in, out, b);
      const double ms =
          timed_ms(ctx, repetitions, [&](gpu::CommandStream& s) { gemm.record(s, cnn::whole(bm), cnn::whole(cm)); });
      const double rate = 2.0 * m * n * kd / (ms * 1e6);
      if (rate > peaks.matmul_gflop_s) {
        peaks.matmul_gflop_s = rate;
        peaks.matmul_blocking = std::to_string(b.pixels) + " px x " + std::to_string(b.channels) + " ch" +
                                (b.kernel == cnn::ConvKernel::uniform ? ", uniform weights" : "");
      }
    }
  }
  ctx.set_dispatch_profile(attached);
  return peaks;
}

DevicePeaks better_peaks(const DevicePeaks& a, const DevicePeaks& b) {
  DevicePeaks p = a;
  p.copy_storage_gb_s = std::max(a.copy_storage_gb_s, b.copy_storage_gb_s);
  p.copy_texels_gb_s = std::max(a.copy_texels_gb_s, b.copy_texels_gb_s);
  p.copy_gb_s = std::max(a.copy_gb_s, b.copy_gb_s);
  if (b.matmul_gflop_s > a.matmul_gflop_s) {
    p.matmul_gflop_s = b.matmul_gflop_s;
    p.matmul_blocking = b.matmul_blocking;
  }
  return p;
}

std::vector<RooflineRow> roofline(const std::vector<gpu::KernelProfile>& kernels, const DevicePeaks& peaks) {
  std::vector<RooflineRow> rows;
  for (const auto& k : kernels) {
    RooflineRow r{k};
    const double bytes = k.read_bytes + k.written_bytes;
    r.gb_s = k.ms > 0 ? bytes / (k.ms * 1e6) : 0.0;
    r.gflop_s = k.ms > 0 && k.flops_known ? k.flops / (k.ms * 1e6) : 0.0;
    r.bandwidth_ratio = ratio(r.gb_s, peaks.copy_gb_s);
    r.compute_ratio = ratio(r.gflop_s, peaks.matmul_gflop_s);
    const double t_mem = ratio(bytes, peaks.copy_gb_s * 1e6);
    const double t_flop = k.flops_known ? ratio(k.flops, peaks.matmul_gflop_s * 1e6) : 0.0;
    r.bound = t_flop > t_mem ? "compute" : "memory";
    r.roofline_fraction = ratio(std::max(t_mem, t_flop), k.ms);
    rows.push_back(r);
  }
  return rows;
}

std::string roofline_table(const std::vector<RooflineRow>& rows, const DevicePeaks& peaks, std::size_t frames) {
  std::string out;
  char line[320];
  std::snprintf(line, sizeof line,
                "roofline (medians per frame over %zu frames; ceilings, the better of before and after the frames in this run: "
                "copy %.2f GB/s read+written (storage reads %.2f, texel reads %.2f), matrix product %.2f GFLOP/s, %s)\n",
                frames, peaks.copy_gb_s, peaks.copy_storage_gb_s, peaks.copy_texels_gb_s, peaks.matmul_gflop_s,
                peaks.matmul_blocking.c_str());
  out += line;
  std::snprintf(line, sizeof line, "%-26s %-28s %6s %8s %8s %8s %9s %7s %8s %6s %6s %7s %s\n", "stage", "kernel", "disp",
                "ms", "MB read", "MB wrtn", "MFLOP", "GB/s", "GFLOP/s", "%copy", "%mm", "%roof", "bound (cost from)");
  out += line;
  double total_ms = 0;
  for (const auto& r : rows) {
    total_ms += r.k.ms;
    char flops[16], gflops[16], mm[16];
    if (r.k.flops_known) {
      std::snprintf(flops, sizeof flops, "%.2f", r.k.flops * 1e-6);
      std::snprintf(gflops, sizeof gflops, "%.2f", r.gflop_s);
      std::snprintf(mm, sizeof mm, "%.0f", 100 * r.compute_ratio);
    } else {
      std::snprintf(flops, sizeof flops, "-");
      std::snprintf(gflops, sizeof gflops, "-");
      std::snprintf(mm, sizeof mm, "-");
    }
    std::snprintf(line, sizeof line, "%-26.26s %-28.28s %6.0f %8.3f %8.3f %8.3f %9s %7.2f %8s %6.0f %6s %7.0f %s (%s)\n",
                  r.k.stage.c_str(), r.k.kernel.c_str(), r.k.dispatches, r.k.ms, r.k.read_bytes * 1e-6,
                  r.k.written_bytes * 1e-6, flops, r.gb_s, gflops, 100 * r.bandwidth_ratio, mm,
                  100 * r.roofline_fraction, r.bound, r.k.cost_source.c_str());
    out += line;
  }
  std::snprintf(line, sizeof line, "%-55s %8.3f ms of dispatches per frame (median per kernel, summed)\n", "total",
                total_ms);
  out += line;
  out += "cost from: annotated = the stage's model of the dispatch's access pattern; kernel model = a per-invocation\n"
         "model times the invocations; bindings = the declared ranges of its buffers, an upper bound (buffers declared\n"
         "at capacity, such as the label tables, make %copy meaningless there). %roof = time at the roofline / time.\n";
  return out;
}

nlohmann::json roofline_json(const std::vector<RooflineRow>& rows, const DevicePeaks& peaks, std::size_t frames) {
  nlohmann::json kernels = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json k{{"stage", r.k.stage},
                     {"kernel", r.k.kernel},
                     {"dispatches", r.k.dispatches},
                     {"ms", r.k.ms},
                     {"read_bytes", r.k.read_bytes},
                     {"written_bytes", r.k.written_bytes},
                     {"gb_s", r.gb_s},
                     {"copy_ratio", r.bandwidth_ratio},
                     {"roofline_fraction", r.roofline_fraction},
                     {"bound", r.bound},
                     {"cost_source", r.k.cost_source}};
    if (r.k.flops_known) {
      k["flops"] = r.k.flops;
      k["gflop_s"] = r.gflop_s;
      k["matmul_ratio"] = r.compute_ratio;
    } else {
      k["flops"] = nullptr;
      k["gflop_s"] = nullptr;
      k["matmul_ratio"] = nullptr;
    }
    kernels.push_back(std::move(k));
  }
  return {{"frames", frames},
          {"copy_gb_s", peaks.copy_gb_s},
          {"copy_storage_gb_s", peaks.copy_storage_gb_s},
          {"copy_texels_gb_s", peaks.copy_texels_gb_s},
          {"matmul_gflop_s", peaks.matmul_gflop_s},
          {"matmul_blocking", peaks.matmul_blocking},
          {"kernels", std::move(kernels)}};
}

}  // namespace semap::cli

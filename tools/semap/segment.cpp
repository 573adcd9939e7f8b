// `semap segment SEQUENCE --out DIR`: the Low-Res Net on every frame of a sequence, class maps
// written as PNG in the DESIGN.md palette (40×30 network cells shown ×8 at 320×240), and the
// frame-wise metrics (pixel accuracy, class average, mean IoU at 40×30 and at 320×240) when
// the sequence has labels: as text in metrics.txt and as DESIGN.md's keys in stats.json
// (`semantic` at 320×240, `semantic_cells` at the network's resolution; mode "frame").
#include "cnn/embedded_model.hpp"
#include "export/stats_json.hpp"
#include "cnn/network.hpp"
#include "export/output_file.hpp"
#include "gpu/stage_statistics.hpp"
#include "base/classes.hpp"
#include "io/frame_source.hpp"
#include "options/args.hpp"
#include "options/environment.hpp"
#include "semantic/semantic_metrics.hpp"
#include "semap/command.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace {

using namespace semap;

cv::Mat colourise(const cv::Mat& ids) {
  cv::Mat bgr(ids.size(), CV_8UC3);
  for (int y = 0; y < ids.rows; ++y)
    for (int x = 0; x < ids.cols; ++x) {
      const auto c = class_colours[std::min<int>(ids.at<std::uint8_t>(y, x), class_count - 1)];
      bgr.at<cv::Vec3b>(y, x) = {c.b, c.g, c.r};
    }
  return bgr;
}

// The training labels' convention (tools/train/dataset.py): each cell takes the most frequent
// known class (1..13) of its block, ties to the lowest id, 0 when the block has none.
cv::Mat cell_labels(const cv::Mat& labels, int scale, int classes) {
  cv::Mat cells(labels.rows / scale, labels.cols / scale, CV_8UC1);
  std::vector<int> count(static_cast<std::size_t>(classes));
  for (int y = 0; y < cells.rows; ++y)
    for (int x = 0; x < cells.cols; ++x) {
      std::fill(count.begin(), count.end(), 0);
      for (int dy = 0; dy < scale; ++dy)
        for (int dx = 0; dx < scale; ++dx) {
          const int l = labels.at<std::uint8_t>(y * scale + dy, x * scale + dx);
          if (l > 0 && l < classes) ++count[static_cast<std::size_t>(l)];
        }
      int best = 0;
      for (int c = 1; c < classes; ++c)
        if (count[static_cast<std::size_t>(c)] > count[static_cast<std::size_t>(best)]) best = c;
      cells.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(best);
    }
  return cells;
}

std::string summary_line(const char* what, const semantic::SemanticSummary& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4) << what << ": pixel accuracy " << s.pixel_acc << ", class average "
    << s.class_acc << ", mean IoU " << s.miou << " (" << s.frames << " frames, " << s.pixels << " pixels)";
  return o.str();
}

int segment(std::span<const std::string> argv) {
  cli::Args args("segment",
                 "SEQUENCE --out DIR [--model FILE.onnx] [--start N] [--max-frames N] [--every K] [--device NAME]", argv);
  const std::string out_dir = args.text("out", "", "folder for the class maps (created)");
  const std::string model_path =
      args.text("model", "", "ONNX model (default: the shipped engine/cnn/models/lowres_net.onnx built into semap)");
  const long start = args.integer("start", 0, "skip this many frames", 0, 1L << 40);
  const long max_frames = args.integer("max-frames", 0, "stop after this many frames (0: all)", 0, 1L << 40);
  const long every = args.integer(
      "every", 1, "run the network on every K-th frame only (frames K, 2K, ...: the evaluation protocol's, K = 10)", 1,
      1L << 30);
  const std::string device = args.text("device", "", "Vulkan device by index or name substring");
  const bool cells = args.flag("cells", "also write the 40x30 class maps (one pixel per network cell)");
  const bool check = args.flag("check", "on the first frame, compare every layer with the CPU reference and stop");
  const auto sequence = args.positional("SEQUENCE", "a sequence folder, image, .oni file or synth[:SEED]", true);
  if (args.help_requested()) {
    std::cout << args.help();
    return 0;
  }
  args.finish();
  if (out_dir.empty()) throw cli::UsageError("segment: --out DIR is required");

  cnn::Model model = cnn::load_model(model_path);
  const auto in = model.input_shape(), out = model.output_shape();
  if (in.c != 3) throw std::runtime_error("segment: the model takes " + std::to_string(in.c) + " input channels, not RGB");
  if (in.w % out.w || in.h % out.h || in.w / out.w != in.h / out.h)
    throw std::runtime_error("segment: the model's output is not an integer downscale of its input");
  const int scale = static_cast<int>(in.w / out.w);
  if (out.c != std::uint32_t(class_count))
    throw std::runtime_error("segment: the model outputs " + std::to_string(out.c) + " classes; semap's class set has " +
                             std::to_string(class_count) + " (0 unknown + the 13 of DESIGN.md), so its class maps and "
                             "metrics would be wrong");

  io::SourceOptions options;
  options.start = static_cast<std::size_t>(start);
  options.max_frames = static_cast<std::size_t>(max_frames);
  options.width = static_cast<int>(in.w);
  options.height = static_cast<int>(in.h);
  auto source = io::open_source(*sequence, options);

  gpu::ContextConfig config;
  config.device = device;
  cli::apply_device_environment(config);
  config.pipeline_cache = cli::default_pipeline_cache_path();
  gpu::Context ctx(config);
  std::optional<cnn::Model> check_model;
  if (check) check_model = model;
  cnn::Network net(ctx, std::move(model), {.timed_layers = false});
  gpu::CommandStream stream(ctx, 0, 8);
  exporter::OutputFolder folder(out_dir);  // the earlier run's class maps go, other files stay
  std::cerr << "segment: " << source->description() << " on " << ctx.info().name << ", " << in.w << "x" << in.h
            << " -> " << out.w << "x" << out.h << " x " << out.c << " classes\n";

  semantic::SemanticMetrics cells_metrics(out.c), full_metrics(out.c);
  std::vector<double> forward_ms;
  std::vector<std::uint32_t> labels(std::size_t{out.w} * out.h);
  std::size_t frames = 0;
  while (auto frame = source->next()) {
    if (frame->rgb.cols != int(in.w) || frame->rgb.rows != int(in.h) || frame->rgb.type() != CV_8UC3)
      throw std::runtime_error("segment: frame " + frame->name + " is not " + std::to_string(in.w) + "x" +
                               std::to_string(in.h) + " RGB");
    if ((frame->index + 1) % std::size_t(every) != 0) continue;
    const cv::Mat rgb = frame->rgb.isContinuous() ? frame->rgb : frame->rgb.clone();
    if (check_model) {
      cnn::Network debug(ctx, *check_model, {.reuse_memory = false});
      const auto input = cnn::preprocess_cpu(std::span(rgb.data, rgb.total() * 3), in.w, in.h);
      if (const auto d = debug.first_difference(input)) {
        std::cout << "check: frame " << frame->name << ": layer '" << d->layer << "' (" << d->op << ") differs first, at"
                  << " channel " << d->channel << ", y " << d->y << ", x " << d->x << ": GPU " << d->gpu << ", CPU "
                  << d->cpu << "\n";
        return 1;
      }
      std::cout << "check: frame " << frame->name << ": every layer matches the CPU reference\n";
      return 0;
    }
    net.rgb8().write(std::span(reinterpret_cast<const std::byte*>(rgb.data), rgb.total() * 3));
    const auto t0 = std::chrono::steady_clock::now();
    stream.begin();
    net.record_from_rgb8(stream);
    stream.submit();
    stream.wait();
    forward_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    net.labels().download(labels);

    cv::Mat ids(int(out.h), int(out.w), CV_8UC1);
    for (std::size_t i = 0; i < labels.size(); ++i) ids.data[i] = static_cast<std::uint8_t>(labels[i]);
    cv::Mat full;
    cv::resize(ids, full, {}, scale, scale, cv::INTER_NEAREST);
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06zu", frame->index);
    folder.write_png(std::string(stem) + ".png", colourise(full));
    if (cells) folder.write_png(std::string(stem) + "_cells.png", colourise(ids));

    if (!frame->labels.empty()) {
      const cv::Mat truth = frame->labels.isContinuous() ? frame->labels : frame->labels.clone();
      const cv::Mat truth_cells = cell_labels(truth, scale, int(out.c));
      cells_metrics.add(std::span(ids.data, ids.total()), std::span(truth_cells.data, truth_cells.total()));
      full_metrics.add(std::span(full.data, full.total()), std::span(truth.data, truth.total()));
    }
    ++frames;
  }

  std::ostringstream report;
  report << "frames " << frames << ", forward " << std::fixed << std::setprecision(1) << gpu::median(forward_ms)
         << " ms median (preprocess + network + argmax, one submission) on " << ctx.info().name << "\n";
  if (full_metrics.summary().frames > 0) {
    report << summary_line("40x30 cells (truth: known-class majority of each 8x8 block)", cells_metrics.summary())
           << "\n"
           << summary_line("320x240 pixels (cells upsampled x8)", full_metrics.summary()) << "\n";
    const auto s = full_metrics.summary();
    for (std::size_t c = 1; c < s.per_class_acc.size(); ++c)
      if (s.per_class_acc[c] == s.per_class_acc[c])
        report << "  " << std::left << std::setw(10) << class_names[c] << std::right << std::setprecision(4)
               << " accuracy " << s.per_class_acc[c] << "  IoU " << s.per_class_iou[c] << "\n";
  } else {
    report << "no labels in the sequence: no metrics\n";
  }
  std::cout << report.str();
  folder.write("metrics.txt", report.str());

  exporter::RunStats stats;
  stats.source = source->description();
  stats.device = ctx.info().name;
  stats.mode = "frame";
  stats.frames = stats.timed_frames = frames;
  double forward_s = 0;
  for (const double ms : forward_ms) forward_s += ms / 1000.0;
  stats.fps = forward_s > 0 ? double(frames) / forward_s : 0.0;  // the network alone, one frame at a time
  if (!forward_ms.empty()) stats.stages_ms["cnn"] = gpu::median(forward_ms);
  if (full_metrics.summary().frames > 0) {
    stats.semantic = full_metrics.summary();
    stats.semantic_cells = cells_metrics.summary();
  }
  exporter::write_stats_json(folder.file("stats.json"), stats);
  return 0;
}

SEMAP_COMMAND(segment, "segment", "run the Low-Res Net on a sequence: class-map PNGs and frame-wise metrics",
              segment);

}  // namespace

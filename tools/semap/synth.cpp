// `semap synth`: synthetic indoor sequences (TUM layout + labels/), the CNN's training set, and
// contact sheets of any source.
#include "io/contact_sheet.hpp"
#include "io/synth_source.hpp"
#include "options/args.hpp"
#include "semap/command.hpp"

#include <chrono>
#include <limits>
#include <iostream>

namespace {

int synth(std::span<const std::string> argv) {
  semap::cli::Args args("synth",
                        "--out DIR [--seed S] [--frames N] [--motion handheld|fast]\n"
                        "       semap synth --training-set --out DIR [--rooms R] [--views V] [--seed S]\n"
                        "       semap synth --sheet FILE.png [--source PATH] [--seed S]",
                        argv);
  const bool training = args.flag("training-set", "write many random rooms and views, split by room into train/ and val/");
  const bool clean = args.flag("clean", "no sensor noise: exact depth, noise-free colour");
  const auto out = args.optional_text("out", "output folder");
  const auto sheet = args.optional_text("sheet", "write a contact sheet PNG (rgb | depth | labels) instead");
  const auto source_path = args.optional_text("source", "with --sheet: any input semap reads (default: the synthetic sequence)");
  const long seed = args.integer("seed", 1, "room / scene seed", 0, std::numeric_limits<long>::max());
  const long frames = args.integer("frames", 300, "frames of the sequence", 1, 10000000);
  const std::string motion = args.text("motion", "handheld", "camera motion: handheld or fast");
  const long width = args.integer("width", 320, "image width", 16, 4096);
  const long height = args.integer("height", 240, "image height", 16, 4096);
  const double max_range = args.real("max-range", 4.5, "depth sensor range, metres", 0.5, 20.0);
  const long threads = args.integer("threads", 0, "worker threads (0 = all; output does not depend on it)", 0, 256);
  const long rooms = args.integer("rooms", 100, "training set: rooms", 1, 1000000);
  const long views = args.integer("views", 20, "training set: views per room", 1, 100000);
  const double val_fraction = args.real("val-fraction", 0.1, "training set: fraction of rooms held out for validation", 0.0, 0.9);
  const long sheet_frames = args.integer("sheet-frames", 6, "with --sheet: rows", 1, 64);
  if (args.help_requested()) {
    std::cout << args.help();
    return 0;
  }
  args.finish();
  if (motion != "handheld" && motion != "fast") throw semap::cli::UsageError("synth: --motion must be handheld or fast");

  semap::io::synth::RenderOptions render;
  render.sensor_noise = !clean;
  render.kinect.max_range = float(max_range);
  const auto start = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  if (sheet) {
    semap::io::SourceOptions so;
    so.width = int(width), so.height = int(height);
    std::unique_ptr<semap::io::FrameSource> source;
    std::string title;
    if (source_path) {
      source = semap::io::open_source(*source_path, so);
    } else {
      semap::io::SynthOptions o;
      o.seed = std::uint64_t(seed), o.frames = std::size_t(frames), o.width = int(width), o.height = int(height);
      o.motion = motion == "fast" ? semap::io::synth::Motion::fast : semap::io::synth::Motion::handheld;
      o.render = render;
      source = std::make_unique<semap::io::SyntheticSource>(o, so);
    }
    title = source->description();
    const std::size_t total = source->size().value_or(std::size_t(sheet_frames));
    const std::size_t stride = std::max<std::size_t>(1, total / std::size_t(sheet_frames));
    std::vector<semap::io::Frame> picked;
    if (const auto* s = dynamic_cast<const semap::io::SyntheticSource*>(source.get())) {  // render only those shown
      for (std::size_t i = 0; i < std::size_t(sheet_frames) && i * stride < total; ++i) picked.push_back(s->frame(i * stride));
    } else {
      picked = semap::io::sample_frames(*source, std::size_t(sheet_frames), stride);
    }
    semap::io::write_rgb_png(*sheet, semap::io::contact_sheet(picked, title));
    std::cout << "wrote " << *sheet << " (" << picked.size() << " frames of " << title << ")\n";
    return 0;
  }
  if (!out) throw semap::cli::UsageError("synth: --out DIR is required");

  if (training) {
    semap::io::TrainingSetOptions o;
    o.seed = std::uint64_t(seed), o.rooms = std::size_t(rooms), o.views = std::size_t(views);
    o.val_fraction = val_fraction, o.width = int(width), o.height = int(height), o.render = render;
    o.threads = unsigned(threads);
    const auto s = semap::io::write_training_set(*out, o);
    const double t = seconds();
    std::cout << "wrote " << s.train.frames << " training frames (" << s.train_rooms << " rooms) and " << s.val.frames
              << " validation frames (" << s.val_rooms << " rooms) to " << *out << " in " << t << " s ("
              << double(s.train.frames + s.val.frames) / t << " frames/s)\n";
    return 0;
  }
  semap::io::SynthOptions o;
  o.seed = std::uint64_t(seed), o.frames = std::size_t(frames), o.width = int(width), o.height = int(height);
  o.motion = motion == "fast" ? semap::io::synth::Motion::fast : semap::io::synth::Motion::handheld;
  o.render = render;
  o.threads = unsigned(threads);
  const auto counts = semap::io::write_sequence(*out, o);
  const double t = seconds();
  std::cout << "wrote " << counts.frames << " frames to " << *out << " in " << t << " s (" << double(counts.frames) / t
            << " frames/s)\n";
  return 0;
}

SEMAP_COMMAND(synth, "synth", "synthetic indoor RGB-D sequences with ground truth, training sets, contact sheets", synth);

}  // namespace

// semap's installed API in a few lines: frames of a synthetic room (any source io::open_source
// reads works the same: a TUM folder, "openni", an .oni file) go through the whole pipeline;
// the program prints each frame's pose and, at the end, how many surfels the map holds per class.
//   semap_example [FRAMES] [--validation]
#include "base/classes.hpp"
#include "io/frame_source.hpp"
#include "pipeline/pipeline.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>

int main(int argc, char** argv) try {
  std::size_t frames = 5;
  bool validation = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--validation") == 0) validation = true;
    else frames = std::strtoul(argv[i], nullptr, 10);
  }

  semap::gpu::ContextConfig device;
  // The engine reads no environment; like the semap programs, this one lets SEMAP_DEVICE choose.
  if (const char* name = std::getenv("SEMAP_DEVICE")) device.device = name;
  device.validation = device.synchronization_validation = validation;
  semap::gpu::Context ctx(device);

  semap::io::SourceOptions input;
  input.max_frames = frames;
  const auto source = semap::io::open_source("synth:7", input);
  std::printf("%s on %s\n", source->description().c_str(), ctx.info().name.c_str());

  semap::pipeline::PipelineConfig config;  // the method of the paper with the shipped model
  config.slam.map.capacity = 500'000;
  std::unique_ptr<semap::pipeline::Pipeline> pipeline;
  while (const auto frame = source->next()) {
    if (!pipeline)  // start at the first ground-truth pose, so the trajectory is in the room's frame
      pipeline = std::make_unique<semap::pipeline::Pipeline>(ctx, source->intrinsics(), config,
                                                             frame->gt_pose.value_or(Eigen::Isometry3d::Identity()));
    const auto report = pipeline->process(*frame);
    const Eigen::Vector3d t = report.pose.translation();
    const Eigen::Quaterniond q(report.pose.linear());
    std::printf("frame %zu %s  t = (%.3f, %.3f, %.3f)  q = (%.3f, %.3f, %.3f, %.3f)\n", report.frame,
                report.tracked ? "tracked" : "LOST   ", t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  }
  if (!pipeline) {
    std::fprintf(stderr, "no frames\n");
    return 1;
  }

  const auto map = pipeline->surfel_semantics();
  const auto& classes = map.classes;
  std::size_t count[semap::class_count] = {};
  for (const auto c : classes) ++count[c < semap::class_count ? c : 0];
  std::printf("%zu surfels, %u segment labels; surfels per class:\n", classes.size(),
              pipeline->semantic().counts().labels);
  for (int c = 0; c < semap::class_count; ++c)
    if (count[c]) std::printf("  %-10s %zu\n", std::string(semap::class_names[c]).c_str(), count[c]);

  if (validation && !ctx.validation_messages().empty()) {
    std::fprintf(stderr, "%zu validation message(s), first: %s\n", ctx.validation_messages().size(),
                 ctx.validation_messages().front().c_str());
    return 1;
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "semap_example: %s\n", e.what());
  return 1;
}

// `semap devices`: the Vulkan devices, the one semap would choose, and what semap uses of it.
#include "gpu/context.hpp"
#include "options/args.hpp"
#include "options/environment.hpp"
#include "semap/command.hpp"

#include <iomanip>
#include <iostream>

namespace {

std::string version(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

const char* yes(bool b) { return b ? "yes" : "no"; }

int devices(std::span<const std::string> argv) {
  semap::cli::Args args("devices", "[--device NAME|INDEX] [--validation]", argv);
  const std::string device = args.text("device", "", "choose by index or name substring (else SEMAP_DEVICE, else the best)");
  const bool validation = args.flag("validation", "enable the Khronos validation layer with synchronization validation");
  if (args.help_requested()) {
    std::cout << args.help();
    return 0;
  }
  args.finish();

  semap::gpu::ContextConfig config;
  config.device = device;
  semap::cli::apply_device_environment(config);
  config.validation = config.synchronization_validation = validation;
  config.pipeline_cache = semap::cli::default_pipeline_cache_path();
  semap::gpu::Context ctx(config);

  std::cout << "Vulkan devices:\n";
  for (const auto& d : ctx.all_devices())
    std::cout << (d.index == ctx.info().index ? "* " : "  ") << d.index << ": " << d.name << " ["
              << semap::gpu::device_type_name(d.type) << ", Vulkan " << version(d.api_version) << "]\n";
  const auto& d = ctx.info();
  const auto& q = ctx.queues();
  std::cout << "\nchosen: " << d.name << " (" << d.driver << ")\n"
            << "  compute queues        " << q.size() << " in " << ctx.queue_families().size() << " families"
            << (q.size() > 1 ? " (SLAM and CNN on separate queues)" : " (SLAM and CNN share one queue)") << "\n"
            << "  subgroup size         " << d.subgroup_size << (d.subgroup_arithmetic ? " (arithmetic ops)" : "") << "\n"
            << "  shared memory         " << d.max_shared_memory / 1024 << " KiB per workgroup\n"
            << "  workgroup             " << d.max_workgroup_invocations << " invocations, " << d.max_workgroup_size[0]
            << "x" << d.max_workgroup_size[1] << "x" << d.max_workgroup_size[2] << "\n"
            << "  storage buffer range  " << d.max_storage_buffer_range / (1024 * 1024) << " MiB\n"
            << "  push constants        " << d.max_push_constants << " bytes\n"
            << "  device-local memory   " << std::fixed << std::setprecision(1) << d.device_local_bytes / double(1 << 30) << " GiB\n"
            << "  float atomics         " << yes(d.float_atomic_add) << "\n"
            << "  float16 storage       " << yes(d.float16) << "\n"
            << "  64-bit atomics        " << yes(d.int64_atomics) << " (one-pass surfel splat)\n"
            << "  timestamps            " << yes(d.timestamps) << " (period " << std::setprecision(2) << d.timestamp_period_ns << " ns)\n"
            << "  timeline semaphores   " << yes(d.timeline_semaphores) << "\n"
            << "  push descriptors      " << yes(d.push_descriptors) << "\n";
  return 0;
}

SEMAP_COMMAND(devices, "devices", "list Vulkan devices and the features semap uses", devices);

}  // namespace

#include "semap/session.hpp"

#include "gpu/context.hpp"
#include "io/frame_source.hpp"
#include "options/environment.hpp"
#include "pipeline/results.hpp"
#include "semap/stop_signals.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace semap::cli {

void check_writable(const std::string& command, const std::filesystem::path& dir) {
  std::filesystem::path p = std::filesystem::absolute(dir);
  while (!p.empty() && !std::filesystem::exists(p) && p != p.parent_path()) p = p.parent_path();
  if (!std::filesystem::is_directory(p) || access(p.c_str(), W_OK) != 0)
    throw UsageError(command + ": cannot write the results to " + dir.string() + " (" + p.string() +
                     (std::filesystem::is_directory(p) ? " is not writable)" : " is not a folder)"));
}

std::unique_ptr<exporter::OutputFolder> start_results(const std::filesystem::path& dir, pipeline::Runner& runner,
                                                      ProgressLine& progress) {
  auto folder = std::make_unique<exporter::OutputFolder>(dir);
  if (!folder->removed().empty())
    progress.note("removed the " + std::to_string(folder->removed().size()) + " files of the earlier run in " +
                  dir.string());
  pipeline::write_running_stats(*folder, runner);
  return folder;
}

int write_errors_status(const exporter::RunStats& stats, ProgressLine& progress) {
  for (const auto& e : stats.write_errors) progress.note("error: " + e);
  return stats.write_errors.empty() ? 0 : 1;
}

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  char b[16];
  std::snprintf(b, sizeof b, "%.1f%%", 100.0 * fraction);
  return b;
}

int run_session(const std::string& command, const SessionOptions& o, const SessionHooks& hooks) {
  ProgressLine progress(command, !o.quiet, o.progress_every);
  StopSignals signals;  // before the slow set-up, so that Ctrl-C there also stops cleanly

  std::function<void(const std::string&)> warn_sink = [&](const std::string& m) { progress.warn(m); };
  io::SourceOptions so;
  so.on_warning = [&](const std::string& m) { warn_sink(m); };
  auto source = open_input(o, so);

  std::atomic<std::size_t> validation_messages{0};
  gpu::ContextConfig cc;
  cc.device = o.device;
  apply_device_environment(cc);
  cc.validation = cc.synchronization_validation = o.validation;
  cc.pipeline_cache = default_pipeline_cache_path();
  cc.on_validation_message = [&](std::string_view m) {
    ++validation_messages;
    progress.warn("validation: " + std::string(m));
  };
  gpu::Context ctx(cc);
  progress.note(source->description() + " on " + ctx.info().name + ", mode " +
                semantic::mode_name(o.runner.pipeline.semantic.fusion.mode) +
                (source->depth_registered() ? "" : "; depth not registered to colour: tracking on geometry alone"));

  pipeline::Runner runner(ctx, *source, o.runner);
  runner.on_warning = [&](const std::string& m) { progress.warn(m); };
  warn_sink = [&](const std::string& m) { runner.warn(m); };
  runner.on_progress = [&](const pipeline::Progress& p) { progress.update(p); };
  if (hooks.before) hooks.before(runner, progress);

  const auto reason = runner.run(&signals.flag());
  progress.finish();
  if (reason == pipeline::StopReason::interrupted)
    progress.note("interrupted (signal " + std::to_string(signals.signal()) + ") after " +
                  std::to_string(runner.trajectory().size()) + " frames: writing what was built so far");
  const int status = hooks.after ? hooks.after(runner, progress) : 0;
  warn_sink = [&](const std::string& m) { progress.warn(m); };

  if (status != 0) return status;  // a file that could not be written outranks the signal's status
  if (reason == pipeline::StopReason::interrupted) return 128 + (signals.signal() ? signals.signal() : 2);
  if (reason == pipeline::StopReason::error || reason == pipeline::StopReason::unreadable_input) return 1;
  if (validation_messages > 0) {
    progress.note(std::to_string(validation_messages.load()) + " Vulkan validation message(s)");
    return 1;
  }
  return 0;
}

}  // namespace semap::cli

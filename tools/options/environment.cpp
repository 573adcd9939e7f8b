#include "options/environment.hpp"

#include <cstdlib>

namespace semap::cli {

void apply_device_environment(gpu::ContextConfig& config) {
  if (!config.device.empty()) return;
  if (const char* env = std::getenv("SEMAP_DEVICE"); env && *env) {
    config.device = env;
    config.device_origin = "SEMAP_DEVICE";
  }
}

gpu::ContextConfig default_context_config() {
  gpu::ContextConfig config;
  apply_device_environment(config);
  return config;
}

std::filesystem::path default_pipeline_cache_path() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "semap" / "pipeline-cache.bin";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "semap" / "pipeline-cache.bin";
  return {};
}

}  // namespace semap::cli

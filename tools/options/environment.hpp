// The environment variables semap's programs (the CLI, the tests, the benchmarks) honour. The
// engine reads none itself: these helpers turn them into the configuration it is given.
#pragma once

#include "gpu/context.hpp"

#include <filesystem>

namespace semap::cli {

// SEMAP_DEVICE (an index or part of a device name) when `config` names no device; errors about
// that choice then name SEMAP_DEVICE as where it came from.
void apply_device_environment(gpu::ContextConfig& config);
// A default ContextConfig with the environment applied, for programs that set nothing else.
gpu::ContextConfig default_context_config();

// $XDG_CACHE_HOME/semap/pipeline-cache.bin, else ~/.cache/semap/pipeline-cache.bin; empty (no
// cache file) when neither variable is set.
std::filesystem::path default_pipeline_cache_path();

}  // namespace semap::cli

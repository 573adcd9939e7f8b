// The Vulkan context every benchmark program shares: created once (no validation: timings are
// of the engine, not of the layer), naming the device on stderr so each result says where it ran.
#pragma once

#include "gpu/context.hpp"
#include "options/environment.hpp"

#include <cstdio>
#include <memory>

namespace semap::bench {

inline gpu::Context& context() {
  static auto ctx = [] {
    auto c = std::make_unique<gpu::Context>(cli::default_context_config());
    std::fprintf(stderr, "device: %s\n", c->info().name.c_str());
    return c;
  }();
  return *ctx;
}

}  // namespace semap::bench

#include "support/gpu_fixture.hpp"

#include "options/environment.hpp"

#include <iostream>
#include <memory>

namespace semap::test {

gpu::Context& gpu_context() {
  static std::unique_ptr<gpu::Context> ctx = [] {
    gpu::ContextConfig config = cli::default_context_config();  // SEMAP_DEVICE, as the CLI
    config.validation = true;
    config.synchronization_validation = true;
    config.on_validation_message = [](std::string_view m) { std::cerr << "[validation] " << m << "\n"; };
    auto c = std::make_unique<gpu::Context>(config);
    std::cerr << "[semap test] device: " << c->info().name << ", " << c->queues().size() << " compute queue(s)\n";
    return c;
  }();
  return *ctx;
}

void GpuTest::SetUp() { gpu_context().clear_validation_messages(); }

void GpuTest::TearDown() {
  const auto messages = gpu_context().validation_messages();
  EXPECT_TRUE(messages.empty()) << messages.size() << " validation message(s), first: " << messages.front();
  gpu_context().clear_validation_messages();
}

}  // namespace semap::test

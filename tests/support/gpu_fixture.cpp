#include "support/gpu_fixture.hpp"

#include "options/environment.hpp"

#include <cstdlib>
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

std::optional<std::filesystem::path> data_dir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("SEMAP_DATA"); env && *env) {
    dir = env;
  } else if (const char* src = std::getenv("SEMAP_SOURCE_DIR"); src && *src) {
    dir = std::filesystem::path(src) / ".." / "shared" / "data";
  } else {
    dir = std::filesystem::path("..") / "shared" / "data";
  }
  if (std::filesystem::is_directory(dir)) return std::filesystem::weakly_canonical(dir);
  return std::nullopt;
}

std::string data_dir_hint() {
  return "real RGB-D data not found: set SEMAP_DATA or place ../shared/data beside the project";
}

}  // namespace semap::test

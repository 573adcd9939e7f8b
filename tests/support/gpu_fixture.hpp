// GPU tests run on one shared Context per test program, created with the Khronos validation
// layer and synchronization validation. Every test using GpuTest fails if the layer printed
// anything while it ran.
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/context.hpp"

#include <gtest/gtest.h>

namespace semap::test {

gpu::Context& gpu_context();

class GpuTest : public ::testing::Test {
protected:
  void SetUp() override;
  void TearDown() override;
  gpu::Context& ctx() { return gpu_context(); }
};

// Records with `record(stream)` into a fresh stream, submits once and waits.
template <typename Record>
void run_once(gpu::Context& ctx, Record record) {
  gpu::CommandStream s(ctx);
  s.begin();
  record(s);
  s.submit();
  s.wait();
}

}  // namespace semap::test

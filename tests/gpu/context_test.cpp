#include "gpu/context.hpp"
#include "gpu/vk_check.hpp"
#include "options/environment.hpp"
#include "support/gpu_fixture.hpp"

#include <gmock/gmock.h>

#include <cstdlib>

namespace semap::gpu {
namespace {

using ::testing::HasSubstr;
using test::GpuTest;

TEST_F(GpuTest, ChoosesADeviceWithComputeQueues) {
  EXPECT_FALSE(ctx().info().name.empty());
  ASSERT_FALSE(ctx().queues().empty());
  for (const auto& q : ctx().queues()) EXPECT_TRUE(q.flags & VK_QUEUE_COMPUTE_BIT);
  EXPECT_GT(ctx().info().subgroup_size, 0u);
  EXPECT_TRUE(ctx().info().timeline_semaphores);
  EXPECT_TRUE(ctx().validation_enabled());
}

TEST_F(GpuTest, UnknownDeviceNameIsAnErrorListingTheDevices) {
  ContextConfig config;
  config.device = "nonexistent";
  try {
    Context other(config);
    FAIL() << "a device named 'nonexistent' was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'nonexistent' matches no Vulkan device"));
    EXPECT_THAT(e.what(), HasSubstr(ctx().info().name));
  }
}

TEST_F(GpuTest, DeviceIndexOutOfRangeIsAnError) {
  ContextConfig config;
  config.device = "99";
  EXPECT_THROW(Context other(config), std::runtime_error);
}

TEST_F(GpuTest, NameSubstringChoosesThatDeviceCaseInsensitively) {
  ContextConfig config;
  std::string name = ctx().info().name.substr(0, 4);
  for (auto& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  config.device = name;
  Context other(config);
  EXPECT_EQ(other.info().name.substr(0, 4), ctx().info().name.substr(0, 4));
}

// SEMAP_DEVICE is read by the programs (tools/options), never by the engine.
TEST_F(GpuTest, EnvironmentVariableOverridesTheDefaultInThePrograms) {
  const std::string previous = std::getenv("SEMAP_DEVICE") ? std::getenv("SEMAP_DEVICE") : "";
  setenv("SEMAP_DEVICE", "nonexistent", 1);
  try {
    Context other{cli::default_context_config()};
    ADD_FAILURE() << "SEMAP_DEVICE=nonexistent was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("SEMAP_DEVICE='nonexistent' matches no Vulkan device"));
  }
  EXPECT_NO_THROW(Context{ContextConfig{}});
  ContextConfig named;
  named.device = ctx().info().name;
  cli::apply_device_environment(named);  // a device the program was told wins over the variable
  EXPECT_EQ(named.device, ctx().info().name);
  if (previous.empty()) unsetenv("SEMAP_DEVICE"); else setenv("SEMAP_DEVICE", previous.c_str(), 1);
}

TEST(VkCheck, ErrorsNameTheCallTheResultAndThePlace) {
  try {
    SEMAP_VK(VK_ERROR_OUT_OF_DEVICE_MEMORY);
    FAIL();
  } catch (const VulkanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("VK_ERROR_OUT_OF_DEVICE_MEMORY"));
    EXPECT_THAT(e.what(), HasSubstr("context_test.cpp"));
    EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
  }
  EXPECT_THROW(SEMAP_VK(VK_ERROR_DEVICE_LOST), DeviceLostError);
  EXPECT_NO_THROW(SEMAP_VK(VK_SUCCESS));
}

}  // namespace
}  // namespace semap::gpu

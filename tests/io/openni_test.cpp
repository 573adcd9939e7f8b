// OpenNI2 plumbing through the DummyDevice driver that Debian's libopenni2-0 ships. Its own test
// program: OpenNI's teardown is known to crash at times, and a crash must not hide other results.
#include "io/openni_source.hpp"

#include <gtest/gtest.h>

namespace semap::io {
namespace {

TEST(OpenNi, DummyDeviceDeliversFramesInTheCommonForm) {
  if (!have_openni()) GTEST_SKIP() << "built without OpenNI2";
  SourceOptions o;
  o.max_frames = 3;
  std::vector<std::string> warnings;
  o.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  std::unique_ptr<FrameSource> src;
  try {
    src = open_source("openni:Dummy", o);
  } catch (const IoError& e) {
    GTEST_SKIP() << "the DummyDevice driver is not installed here: " << e.what();
  }
  EXPECT_NE(src->description().find("OpenNI2"), std::string::npos);
  EXPECT_EQ(src->intrinsics().width, 320);
  EXPECT_EQ(src->intrinsics().height, 240);
  EXPECT_GT(src->intrinsics().fx, 0.0f);
  std::size_t n = 0;
  while (auto f = src->next()) {
    EXPECT_EQ(f->rgb.type(), CV_8UC3);
    EXPECT_EQ(f->depth.type(), CV_32FC1);
    EXPECT_EQ(f->rgb.size(), cv::Size(320, 240));
    EXPECT_EQ(f->depth.size(), cv::Size(320, 240));
    EXPECT_EQ(f->index, n);
    ++n;
  }
  EXPECT_EQ(n, 3u);
}

TEST(OpenNi, NoSuchDeviceIsAClearError) {
  if (!have_openni()) GTEST_SKIP() << "built without OpenNI2";
  try {
    open_source("openni:no-such-device-uri", {});
    ADD_FAILURE() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-device-uri"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_source("/nonexistent/recording.oni", {}), IoError);
}

}  // namespace
}  // namespace semap::io

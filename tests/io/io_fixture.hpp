// Small helpers for io tests: a scratch folder per test, fixture images and warning capture.
#pragma once

#include "io/frame_source.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace semap::io::test {

// A fresh, empty folder named after the running test, removed when the fixture ends.
class ScratchTest : public ::testing::Test {
protected:
  void SetUp() override;
  void TearDown() override;
  const std::filesystem::path& dir() const { return dir_; }
  // Options whose warnings land in warnings_.
  SourceOptions options();
  bool warned(const std::string& needle) const;
  std::vector<std::string> warnings_;

private:
  std::filesystem::path dir_;
};

void write_text(const std::filesystem::path& file, const std::string& text);
void write_image(const std::filesystem::path& file, const cv::Mat& img);  // as given (BGR for colour)
// Runs f, expects IoError, and checks the message contains every needle.
void expect_io_error(const std::function<void()>& f, const std::vector<std::string>& needles);

}  // namespace semap::io::test

#include "io_fixture.hpp"

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <unistd.h>

namespace semap::io::test {

void ScratchTest::SetUp() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  dir_ = std::filesystem::temp_directory_path() /
         ("semap_io_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
}

void ScratchTest::TearDown() { std::filesystem::remove_all(dir_); }

SourceOptions ScratchTest::options() {
  SourceOptions o;
  o.on_warning = [this](const std::string& w) { warnings_.push_back(w); };
  return o;
}

bool ScratchTest::warned(const std::string& needle) const {
  for (const auto& w : warnings_)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

void write_image(const std::filesystem::path& file, const cv::Mat& img) {
  std::filesystem::create_directories(file.parent_path());
  ASSERT_TRUE(cv::imwrite(file.string(), img)) << file;
}

void expect_io_error(const std::function<void()>& f, const std::vector<std::string>& needles) {
  try {
    f();
    ADD_FAILURE() << "expected an IoError";
  } catch (const IoError& e) {
    const std::string what = e.what();
    for (const auto& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
  }
}

}  // namespace semap::io::test

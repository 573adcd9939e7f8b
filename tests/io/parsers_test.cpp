// Issue 15: every number the frame sources read from a file is range-checked, with the file, the
// line and the allowed range in the message; input problems that used to pass silently are warned
// about or rejected. Plain CPU tests (part of the sanitizer build, no Vulkan).
#include "base/checks.hpp"
#include "export/trajectory.hpp"
#include "io/tum_source.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace semap::io {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kCamera = "width 640\nheight 480\nfx 525\nfy 525\ncx 319.5\ncy 239.5\n";

std::string camera_with(const std::string& key, const std::string& value) {
  std::string text;
  bool replaced = false;
  std::istringstream in(kCamera);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + " ", 0) == 0) line = key + " " + value, replaced = true;
    text += line + "\n";
  }
  if (!replaced) text += key + " " + value + "\n";
  return text;
}

TEST(CameraFile, EveryValueIsRangeChecked) {
  const auto error = [](const std::string& key, const std::string& value) {
    return error_of([&] { parse_camera_file(camera_with(key, value), "cam/camera.txt"); });
  };
  EXPECT_EQ(error("fx", "525"), "");
  // The cases, each naming the file, the line and the range.
  EXPECT_THAT(error("depth_scale", "0"), AllOf(HasSubstr("cam/camera.txt:7"), HasSubstr("depth_scale = 0"),
                                               HasSubstr("[0.001, 1000000]")));
  EXPECT_THAT(error("depth_scale", "-5000"), HasSubstr("depth_scale = -5000"));
  EXPECT_THAT(error("fx", "1e30"), AllOf(HasSubstr("cam/camera.txt:3"), HasSubstr("fx = 1e+30"), HasSubstr("[1, 100000]")));
  EXPECT_THAT(error("fx", "inf"), HasSubstr("fx = inf"));
  EXPECT_THAT(error("fy", "1e-30"), HasSubstr("fy = 1e-30"));
  EXPECT_THAT(error("cx", "1e30"), AllOf(HasSubstr("cam/camera.txt:5"), HasSubstr("[-640, 1280]")));
  EXPECT_THAT(error("cy", "nan"), HasSubstr("cy = nan"));
  EXPECT_THAT(error("width", "0"), HasSubstr("width = 0"));
  EXPECT_THAT(error("width", "1e9"), HasSubstr("[1, 16384]"));
  EXPECT_THAT(error("height", "480.5"), HasSubstr("not a whole number"));
  EXPECT_THAT(error_of([] { parse_camera_file(std::string(kCamera) + "fx 500\n", "c.txt"); }),
              AllOf(HasSubstr("c.txt:7"), HasSubstr("given twice"), HasSubstr("line 3")));
  EXPECT_THAT(error_of([] { parse_camera_file("width 640 480\n", "c.txt"); }), HasSubstr("c.txt:1: expected 'key number'"));
}

TEST(TumList, TimestampsMustBeFiniteAndWithinRange) {
  SourceOptions o;
  o.on_warning = [](const std::string&) {};
  EXPECT_THAT(error_of([&] { parse_tum_list("1.0 a.png\ninf b.png\n", "rgb.txt", o); }), HasSubstr("rgb.txt:2"));
  EXPECT_THAT(error_of([&] { parse_tum_list("1.0 a.png\n1e300 b.png\n", "rgb.txt", o); }),
              AllOf(HasSubstr("rgb.txt:2"), HasSubstr("timestamp = 1e+300"), HasSubstr("[-1e+10, 1e+10]")));
  EXPECT_THAT(error_of([&] { parse_tum_list("nan a.png\n", "rgb.txt", o); }), HasSubstr("rgb.txt:1"));
  // A huge line is echoed cut.
  const std::string junk(1 << 20, 'z');
  const std::string e = error_of([&] { parse_tum_list(junk + "\n", "rgb.txt", o); });
  EXPECT_THAT(e, HasSubstr("(1048576 bytes)"));
  EXPECT_LT(e.size(), 300u);
}

TEST(TumList, RepeatedTimestampsAreWarnedAbout) {
  std::vector<std::string> warnings;
  SourceOptions o;
  o.on_warning = [&](const std::string& m) { warnings.push_back(m); };
  const auto list = parse_tum_list("5 a.png\n5 b.png\n5 c.png\n6 d.png\n", "rgb.txt", o);
  EXPECT_EQ(list.size(), 4u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("rgb.txt:2"), HasSubstr("2 of 4 timestamps repeat")));
}

TEST(TumTrajectory, PosesMustBeFiniteAndNear) {
  SourceOptions o;
  o.on_warning = [](const std::string&) {};
  const auto error = [&](const std::string& line) {
    return error_of([&] { parse_tum_trajectory("0 0 0 0 0 0 0 1\n" + line + "\n", "groundtruth.txt", o); });
  };
  EXPECT_EQ(error("1 1 2 3 0 0 0 1"), "");
  EXPECT_THAT(error("1 1e300 0 0 0 0 0 1"), AllOf(HasSubstr("groundtruth.txt:2"), HasSubstr("tx = 1e+300"),
                                                 HasSubstr("(-1e4, 1e4)")));
  EXPECT_THAT(error("1 0 0 10000 0 0 0 1"), HasSubstr("tz = 10000"));
  EXPECT_THAT(error("1 0 nan 0 0 0 0 1"), HasSubstr("groundtruth.txt:2"));
  EXPECT_THAT(error("1 0 0 0 0 0 0 1e200"), AllOf(HasSubstr("groundtruth.txt:2"), HasSubstr("not of unit length")));
  EXPECT_THAT(error("1e11 0 0 0 0 0 0 1"), HasSubstr("timestamp = 1e+11"));
  // eval-trajectory's reader applies the same checks.
  EXPECT_THAT(error_of([] { exporter::parse_tum_trajectory("0 1e300 0 0 0 0 0 1\n", "est.txt"); }),
              AllOf(HasSubstr("est.txt:1"), HasSubstr("tx = 1e+300")));
  EXPECT_THAT(error_of([] { exporter::parse_tum_trajectory("1e300 0 0 0 0 0 0 1\n", "est.txt"); }),
              HasSubstr("timestamp = 1e+300"));
}

class ParserFolder : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("semap_parsers_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  fs::path dir_;
};

TEST_F(ParserFolder, AllEqualTimestampsAreWarnedAbout) {
  // Colour every second, depth all stamped 0: one pair within 0.02 s, and both facts said.
  std::string rgb, depth;
  for (int i = 0; i < 10; ++i) {
    rgb += std::to_string(i) + ".0 rgb/" + std::to_string(i) + ".png\n";
    depth += "0.0 depth/" + std::to_string(i) + ".png\n";
  }
  write("rgb.txt", rgb);
  write("depth.txt", depth);
  write("camera.txt", kCamera);
  std::vector<std::string> warnings;
  SourceOptions o;
  o.on_warning = [&](const std::string& m) { warnings.push_back(m); };
  const auto source = open_tum_folder(dir_, o);
  EXPECT_EQ(source->size(), std::optional<std::size_t>(1));
  std::string all;
  for (const auto& w : warnings) all += w + "\n";
  EXPECT_THAT(all, AllOf(HasSubstr("depth.txt:2: 9 of 10 timestamps repeat"),
                         HasSubstr("only 1 of 10 colour frames have a depth frame")));
  EXPECT_THAT(all, Not(HasSubstr("rgb.txt:")));
}

TEST_F(ParserFolder, AGroundTruthOrCameraFileThatIsAFolderIsAnError) {
  write("rgb.txt", "1 a.png\n2 b.png\n");
  write("depth.txt", "1 a.png\n2 b.png\n");
  fs::create_directories(dir_ / "groundtruth.txt");
  SourceOptions o;
  o.on_warning = [](const std::string&) {};
  EXPECT_THAT(error_of([&] { open_tum_folder(dir_, o); }), AllOf(HasSubstr("groundtruth.txt"), HasSubstr("is a folder")));
  fs::remove(dir_ / "groundtruth.txt");
  fs::create_directories(dir_ / "camera.txt");
  EXPECT_THAT(error_of([&] { open_tum_folder(dir_, o); }), AllOf(HasSubstr("camera.txt"), HasSubstr("is a folder")));
}

TEST(Images, DeclaredSizesBeyondTheLimitAreRefusedBeforeDecoding) {
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3)), png));
  EXPECT_EQ(decode_rgb(png, "a.png").size(), cv::Size(6, 4));
  // IHDR width (bytes 16..19, big-endian) patched to 2^31 - 1.
  auto huge = png;
  huge[16] = 0x7f, huge[17] = huge[18] = huge[19] = 0xff;
  EXPECT_THAT(error_of([&] { decode_rgb(huge, "a.png (frame 3)"); }),
              AllOf(HasSubstr("a.png (frame 3)"), HasSubstr("2147483647x4"), HasSubstr("[1, 16384]")));
  // A PNM header declares its sides in text: 3114x222222 16-bit RGB would be 4 GB, under OpenCV's
  // own pixel cap (found by fuzz_image); comments between the fields are skipped.
  const std::string ppm = "P6\n# made by hand\n3114\n222222\n65535\n";
  EXPECT_THAT(error_of([&] { decode_rgb(std::vector<std::uint8_t>(ppm.begin(), ppm.end()), "c.ppm"); }),
              AllOf(HasSubstr("c.ppm"), HasSubstr("3114x222222"), HasSubstr("[1, 16384]")));
  std::vector<std::uint8_t> small;
  ASSERT_TRUE(cv::imencode(".ppm", cv::Mat(3, 5, CV_8UC3, cv::Scalar(9, 8, 7)), small));
  EXPECT_EQ(decode_rgb(small, "s.ppm").size(), cv::Size(5, 3));
  EXPECT_THAT(error_of([&] { decode_labels(std::vector<std::uint8_t>(png.begin(), png.begin() + 20), "l.png"); }),
              HasSubstr("truncated PNG header"));
  EXPECT_THAT(error_of([&] { decode_depth_u16({}, "d.png"); }), HasSubstr("cannot decode depth image"));
  // Labels beyond the class set and depth of the wrong type still name the file.
  std::vector<std::uint8_t> labels;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(2, 2, CV_8UC1, cv::Scalar(200)), labels));
  EXPECT_THAT(error_of([&] { decode_labels(labels, "l.png"); }), AllOf(HasSubstr("l.png"), HasSubstr("unknown class id 200")));
  EXPECT_THAT(error_of([&] { decode_depth_u16(png, "d.png"); }), HasSubstr("16-bit single-channel"));
}

TEST_F(ParserFolder, ANyuPgmDeclaringAHugeImageIsRefusedBeforeAllocating) {
  write("d.pgm", "P5\n2147483647 2147483647\n65535\n");
  EXPECT_THAT(error_of([&] { read_nyu_pgm(dir_ / "d.pgm"); }),
              AllOf(HasSubstr("d.pgm"), HasSubstr("2147483647x2147483647"), HasSubstr("[1, 16384]")));
}

TEST(Checks, ClipCutsLongValues) {
  EXPECT_EQ(clip("short"), "short");
  EXPECT_EQ(clip(std::string(100, 'a'), 10), "aaaaaaaaaa... (100 bytes)");
}

}  // namespace
}  // namespace semap::io

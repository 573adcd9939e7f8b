// NYU Depth v2 raw dumps and SUN RGB-D frames: the encodings against hand-computed values,
// fixture folders, and the one real frame of each in ../shared/data/formats.
#include "io/dataset_sources.hpp"
#include "io_fixture.hpp"
#include "support/data.hpp"

#include <opencv2/imgcodecs.hpp>

#include <fstream>

namespace semap::io {
namespace {

using test::expect_io_error;
using test::write_image;
using test::write_text;
namespace fs = std::filesystem;

// A 16-bit PGM written the way the NYU dumps are: little-endian despite the format's convention.
void write_nyu_pgm(const fs::path& file, const cv::Mat& values) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << "P5\n" << values.cols << " " << values.rows << "\n65535\n";
  for (int y = 0; y < values.rows; ++y)
    for (int x = 0; x < values.cols; ++x) {
      const std::uint16_t v = values.at<std::uint16_t>(y, x);
      out.put(char(v & 0xff)).put(char(v >> 8));
    }
}

TEST(DepthEncodings, NyuDisparityToMetres) {
  cv::Mat d(1, 4, CV_16UC1);
  d.at<std::uint16_t>(0, 0) = 1000;  // 351.3 / (1092.5 - 1000) = 3.79784 m
  d.at<std::uint16_t>(0, 1) = 839;   // 351.3 / 253.5 = 1.38580 m
  d.at<std::uint16_t>(0, 2) = 2047;  // no reading
  d.at<std::uint16_t>(0, 3) = 1100;  // beyond the formula's pole: no reading
  const cv::Mat m = decode_nyu_disparity(d);
  EXPECT_NEAR(m.at<float>(0, 0), 3.797838f, 1e-5);
  EXPECT_NEAR(m.at<float>(0, 1), 1.385799f, 1e-5);
  EXPECT_EQ(m.at<float>(0, 2), 0.0f);
  EXPECT_EQ(m.at<float>(0, 3), 0.0f);
}

TEST(DepthEncodings, SunBitRotation) {
  cv::Mat raw(1, 3, CV_16UC1);
  const auto encode = [](std::uint16_t mm) { return std::uint16_t((mm << 3) | (mm >> 13)); };
  raw.at<std::uint16_t>(0, 0) = encode(1234);
  raw.at<std::uint16_t>(0, 1) = encode(0);
  raw.at<std::uint16_t>(0, 2) = encode(4567);
  const cv::Mat m = decode_sun_depth(raw);
  EXPECT_FLOAT_EQ(m.at<float>(0, 0), 1.234f);
  EXPECT_EQ(m.at<float>(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 2), 4.567f);
}

using Formats = test::ScratchTest;

TEST_F(Formats, NyuPgmIsLittleEndian) {
  cv::Mat v(3, 5, CV_16UC1);
  for (int i = 0; i < 15; ++i) v.at<std::uint16_t>(i / 5, i % 5) = std::uint16_t(800 + 83 * i);
  write_nyu_pgm(dir() / "d.pgm", v);
  const cv::Mat back = read_nyu_pgm(dir() / "d.pgm");
  ASSERT_EQ(back.size(), v.size());
  EXPECT_EQ(cv::countNonZero(back != v), 0);
  write_text(dir() / "short.pgm", "P5\n5 3\n65535\n\x01\x02");
  expect_io_error([&] { read_nyu_pgm(dir() / "short.pgm"); }, {"short.pgm", "truncated"});
}

TEST_F(Formats, NyuDumpFolderAssociatesByFileTime) {
  cv::Mat disparity(480, 640, CV_16UC1, cv::Scalar(1000));
  const cv::Mat colour(480, 640, CV_8UC3, cv::Scalar(30, 20, 10));
  // Depth 12 ms after colour for the first frame, 5 ms before for the second; one stray depth.
  write_image(dir() / "r-1294886363.000000-1.ppm", colour);
  write_image(dir() / "r-1294886363.033000-2.ppm", colour);
  write_nyu_pgm(dir() / "d-1294886363.012000-3.pgm", disparity);
  write_nyu_pgm(dir() / "d-1294886363.028000-4.pgm", disparity);
  write_nyu_pgm(dir() / "d-1294886364.500000-5.pgm", disparity);
  auto src = open_source(dir(), options());
  EXPECT_EQ(src->size(), std::optional<std::size_t>(2));
  EXPECT_NEAR(src->intrinsics().fx, 518.858f / 2, 1e-3);
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->name, "r-1294886363.000000-1.ppm");
  EXPECT_NEAR(f->depth.at<float>(100, 100), 3.797838f, 1e-5);
  EXPECT_EQ(f->rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));  // BGR file -> RGB frame
}

TEST_F(Formats, SunFrameFolder) {
  cv::Mat raw(480, 640, CV_16UC1);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const std::uint16_t mm = std::uint16_t(1000 + x);
      raw.at<std::uint16_t>(y, x) = std::uint16_t((mm << 3) | (mm >> 13));
    }
  write_image(dir() / "image" / "0000103.jpg", cv::Mat(480, 640, CV_8UC3, cv::Scalar(50, 60, 70)));
  write_image(dir() / "depth" / "0000103.png", raw);
  write_text(dir() / "intrinsics.txt", "529.5 0 365.0\n0 529.5 265.0\n0 0 1\n");
  auto src = open_source(dir(), options());
  EXPECT_FLOAT_EQ(src->intrinsics().fx, 264.75f);
  EXPECT_FLOAT_EQ(src->intrinsics().cx, 182.25f);
  auto f = src->next();
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->depth.at<float>(10, 10), 1.0205f, 1e-4);  // mean of 1.020 and 1.021 m
}

TEST_F(Formats, UnknownLayoutsAreRefused) {
  write_text(dir() / "notes.txt", "nothing here\n");
  expect_io_error([&] { open_source(dir(), options()); }, {"not a known layout"});
  expect_io_error([&] { open_source(dir() / "notes.txt", options()); }, {"notes.txt", "not a known input"});
  write_image(dir() / "lonely_color.png", cv::Mat(480, 640, CV_8UC3, cv::Scalar(1, 2, 3)));
  expect_io_error([&] { open_source(dir() / "lonely_color.png", options()); }, {"no depth image"});
  expect_io_error([&] { intrinsics_preset("freiburg9"); }, {"freiburg9", "freiburg1"});
}

// The real frames: each must decode to a plausible indoor depth map.
void expect_plausible(const Frame& f, double min_valid) {
  ASSERT_EQ(f.depth.size(), cv::Size(320, 240));
  std::vector<float> valid;
  for (int y = 0; y < f.depth.rows; ++y)
    for (int x = 0; x < f.depth.cols; ++x)
      if (f.depth.at<float>(y, x) > 0) valid.push_back(f.depth.at<float>(y, x));
  EXPECT_GT(double(valid.size()), min_valid * 320 * 240);
  ASSERT_FALSE(valid.empty());
  std::sort(valid.begin(), valid.end());
  EXPECT_GT(valid[valid.size() / 2], 0.5f);
  EXPECT_LT(valid[valid.size() / 2], 6.0f);
  EXPECT_GT(valid.front(), 0.2f);
  EXPECT_LT(valid.back(), 12.0f);
}

TEST(RealFormats, TumNyuSunFrames) {
  SEMAP_NEEDS_DATA("formats");
  const fs::path dir = semap::test::data_dir() / "formats";
  for (const char* colour : {"TUM_color.png", "NYU_color.ppm", "SUN_color.jpg"}) {
    SCOPED_TRACE(colour);
    auto src = open_source(dir / colour, {});
    auto f = src->next();
    ASSERT_TRUE(f);
    expect_plausible(*f, 0.5);
    EXPECT_FALSE(src->next());
  }
  // Read as the PGM header claims (big-endian), NYU's values would be nonsense: check we are
  // in the documented 11-bit range instead.
  const cv::Mat raw = read_nyu_pgm(dir / "NYU_depth.pgm");
  double lo = 0, hi = 0;
  cv::minMaxLoc(raw, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 2047.0);
}

}  // namespace
}  // namespace semap::io

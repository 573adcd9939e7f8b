// The labelled PLYs: header, record layout and values, readable by the tests' own PLY reader.
#include "export/colours.hpp"
#include "export/semantic_ply.hpp"
#include "support/ply_reader.hpp"

#include <gtest/gtest.h>

namespace semap::exporter {
namespace {

std::vector<slam::Surfel> surfels() {
  std::vector<slam::Surfel> s(3);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i].pos_conf = glm::vec4(float(i), 2.0f * float(i), -1.0f, 10.0f + float(i));
    s[i].normal_radius = glm::vec4(0, 0, 1, 0.01f * float(i + 1));
    s[i].color_time = glm::vec4(1, 0, 0, 3);
  }
  return s;
}

class SemanticPly : public ::testing::Test {
protected:
  void SetUp() override {
    file_ = std::filesystem::temp_directory_path() /
            ("semap_ply_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".ply");
  }
  void TearDown() override { std::filesystem::remove(file_); }
  std::filesystem::path file_;
};

TEST_F(SemanticPly, ClassColouredRecordsHoldEveryField) {
  const auto s = surfels();
  const std::uint32_t labels[] = {5, 0xFFFFFFFFu, 7};
  const std::uint8_t classes[] = {cls::chair, 0, cls::wall};
  const float confidence[] = {0.75f, 0.0f, 0.5f};
  write_labelled_ply(file_, {s, labels, classes, confidence}, PlyColouring::by_class);
  const auto ply = test::read_ply(file_);
  EXPECT_EQ(ply.format, "binary_little_endian");
  ASSERT_EQ(ply.vertices, 3u);
  EXPECT_EQ(ply.record_bytes, 6 * 4 + 3 + 4 + 1 + 3 * 4u);
  EXPECT_EQ(ply.file_bytes, ply.header_bytes + 3 * ply.record_bytes);
  const auto& r0 = ply.rows[0];
  EXPECT_EQ(r0.at("label"), 5);
  EXPECT_EQ(r0.at("class"), cls::chair);
  EXPECT_FLOAT_EQ(r0.at("class_confidence"), 0.75);
  EXPECT_EQ(r0.at("red"), 52);
  EXPECT_EQ(r0.at("blue"), 246);
  EXPECT_FLOAT_EQ(r0.at("confidence"), 10.0);
  EXPECT_FLOAT_EQ(r0.at("radius"), 0.01f);
  EXPECT_EQ(ply.rows[1].at("label"), -1);  // no label
  EXPECT_EQ(ply.rows[1].at("red") + ply.rows[1].at("green") + ply.rows[1].at("blue"), 0);  // unknown: black
  EXPECT_FLOAT_EQ(ply.rows[2].at("x"), 2.0);
  EXPECT_FLOAT_EQ(ply.rows[2].at("y"), 4.0);
  EXPECT_FLOAT_EQ(ply.rows[2].at("nz"), 1.0);
}

TEST_F(SemanticPly, LabelColouredRecordsUseTheLabelHash) {
  const auto s = surfels();
  const std::uint32_t labels[] = {5, 0xFFFFFFFFu, 7};
  const std::uint8_t classes[] = {4, 0, 12};
  const float confidence[] = {1, 0, 1};
  write_labelled_ply(file_, {s, labels, classes, confidence}, PlyColouring::by_label);
  const auto ply = test::read_ply(file_);
  EXPECT_EQ(ply.rows[0].at("green"), label_colour(5).g);
  EXPECT_EQ(ply.rows[2].at("blue"), label_colour(7).b);
  EXPECT_EQ(ply.rows[1].at("red"), 40);
}

TEST_F(SemanticPly, MismatchedFieldsAreRefused) {
  const auto s = surfels();
  const std::uint32_t labels[] = {1, 2};
  const std::uint8_t classes[] = {1, 2, 3};
  const float confidence[] = {1, 1, 1};
  EXPECT_THROW(write_labelled_ply(file_, {s, labels, classes, confidence}, PlyColouring::by_class),
               std::invalid_argument);
}

}  // namespace
}  // namespace semap::exporter

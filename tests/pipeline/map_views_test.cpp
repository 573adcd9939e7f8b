// The results' pictures: rendered at a multiple of the camera's size, the high-resolution class
// picture shows what the map's own class rendering shows at the camera's size, and the frame
// picture puts the input, the network's classes and the map's side by side.
#include "cnn/embedded_model.hpp"
#include "export/colours.hpp"
#include "small_pipeline.hpp"
#include "pipeline/map_views.hpp"
#include "support/gpu_fixture.hpp"

namespace semap::pipeline {
namespace {

using test::GpuTest;

TEST_F(GpuTest, MapPicturesAtThreeTimesTheCameraSizeShowTheMapsClasses) {
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  const io::SynthOptions so = test::small_room(12, 4);
  io::SyntheticSource source(so);
  Pipeline pipeline(ctx(), source.intrinsics(), test::small_pipeline_config(), source.pose_at(0));
  FrameReport report;
  cv::Mat last_rgb;
  while (auto frame = source.next()) {
    report = pipeline.process(*frame);
    last_rgb = frame->rgb.clone();
  }
  const ImageSize size = pipeline.size();
  ASSERT_EQ(readable_scale(size), 3u);  // 320 × 3 = 960
  const auto semantics = pipeline.surfel_semantics();
  const MapPictures big = render_map_pictures(pipeline, semantics, report.pose, {3, false});
  ASSERT_EQ(big.semantic.width, 960);
  ASSERT_EQ(big.semantic.height, 720);
  ASSERT_EQ(big.colour.width, 960);
  ASSERT_EQ(big.segments.height, 720);

  // Each camera pixel's class (the map's GPU rendering) against the centre of its 3×3 block in
  // the picture: discs are drawn a little larger in pictures (3 px against 1.5), so edges differ.
  const auto classes = pipeline.class_map(report.pose);
  std::size_t both = 0, same = 0;
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::uint8_t c = classes[y * size.width + x];
      const std::uint8_t* p = &big.semantic.rgb[3 * ((std::size_t(3 * y + 1)) * 960 + 3 * x + 1)];
      if (c == 0 || (p[0] == 0 && p[1] == 0 && p[2] == 0)) continue;
      ++both;
      const Rgb8 want = exporter::class_colour(c);
      same += p[0] == want.r && p[1] == want.g && p[2] == want.b;
    }
  EXPECT_GT(both, size.pixels() / 2);
  EXPECT_GT(double(same), 0.97 * double(both)) << same << " of " << both;

  const MapPictures with_legend = render_map_pictures(pipeline, semantics, report.pose, {3, true});
  EXPECT_GT(with_legend.semantic.height, 720);
  EXPECT_THROW(render_map_pictures(pipeline, semantics, report.pose, {0, false}), std::invalid_argument);

  const auto frame_picture = frame_labels_picture(pipeline, last_rgb, report.pose);
  EXPECT_EQ(frame_picture.width, 3 * 2 * int(size.width));
  EXPECT_GT(frame_picture.height, 2 * int(size.height));
  EXPECT_THROW(frame_labels_picture(pipeline, cv::Mat(10, 10, CV_8UC3), report.pose), std::invalid_argument);
}

}  // namespace
}  // namespace semap::pipeline

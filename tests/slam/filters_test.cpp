// The preprocessing additions: bilateral depth filter, intensity per level and its gradient,
// against their CPU references and against OpenCV where it computes the same thing.
#include "slam/bilateral.hpp"
#include "slam/intensity.hpp"
#include "slam/intensity_gradient.hpp"
#include "support/compare.hpp"
#include "support/data.hpp"
#include "support/gpu_fixture.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <random>

namespace semap::slam {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

constexpr ImageSize kOdd{127, 61};
constexpr gpu::MapReads kBothReads[] = {gpu::MapReads::automatic, gpu::MapReads::storage};

// The variant a kernel must have dispatched: its input through a texel buffer unless forced to storage.
std::string variant(const std::string& kernel, gpu::MapReads reads) {
  return reads == gpu::MapReads::storage ? kernel : kernel + "_texels";
}

std::vector<float> noisy_steps(ImageSize size, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.005f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> d(size.pixels());
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      float v = (x < size.width / 2 ? 1.0f : 1.6f) + 0.002f * y + noise(rng);
      if (u(rng) < 0.08f) v = 0.0f;
      d[std::size_t{y} * size.width + x] = v;
    }
  return d;
}

std::vector<std::uint32_t> random_rgba(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint32_t> c(n);
  for (auto& v : c) v = rng() | 0xFF000000u;
  return c;
}

TEST_F(GpuTest, BilateralMatchesReferenceAndKeepsEdges) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(variant("slam/bilateral", reads));
    const auto d = noisy_steps(kOdd, 5);
    TypedBuffer<float> in(ctx(), d.size(), "in"), out(ctx(), d.size(), "out");
    in.upload(d);
    out.poison();
    Bilateral k(ctx(), {}, reads);
    test::run_once(ctx(), [&](auto& s) { k.record(s, in, out, kOdd); });
    ASSERT_EQ(k.last_kernel(), variant("slam/bilateral", reads));
    const auto gpu = out.download();
    EXPECT_TRUE(test::all_close(gpu, bilateral_cpu(d, kOdd), 1e-6f, 1e-5f));
    double noise_in = 0, noise_out = 0;
    std::size_t n = 0;
    for (std::uint32_t y = 0; y < kOdd.height; ++y)
      for (std::uint32_t x = 0; x < kOdd.width; ++x) {
        const std::size_t i = std::size_t{y} * kOdd.width + x;
        if (d[i] == 0.0f) {
          ASSERT_EQ(gpu[i], 0.0f) << "invalid stays invalid";
          continue;
        }
        const float truth = (x < kOdd.width / 2 ? 1.0f : 1.6f) + 0.002f * y;
        ASSERT_NEAR(gpu[i], truth, 0.03f) << "no blending across the 0.6 m step at " << x << "," << y;
        noise_in += (d[i] - truth) * (d[i] - truth);
        noise_out += (gpu[i] - truth) * (gpu[i] - truth);
        ++n;
      }
    EXPECT_LT(noise_out, 0.3 * noise_in) << "the filter smooths sensor noise";
  }
}

// The other radii take the kernel's per-pixel path, the default one its shared window: both
// against the reference, on noisy steps and on a real Kinect frame (TUM fr1, 640x480).
TEST_F(GpuTest, BilateralMatchesReferenceAtEveryRadiusAndOnARealFrame) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(variant("slam/bilateral", reads));
    std::vector<std::pair<std::vector<float>, ImageSize>> images{{noisy_steps(kOdd, 7), kOdd}};
    if (test::have_data("tum-pairs/pair1")) {
      const cv::Mat raw =
          cv::imread((test::data_dir() / "tum-pairs" / "pair1" / "dep_prev.png").string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(raw.empty());
      std::vector<float> d(raw.total());
      for (std::size_t i = 0; i < d.size(); ++i) d[i] = raw.at<std::uint16_t>(int(i)) / 5000.0f;
      images.emplace_back(std::move(d), ImageSize{std::uint32_t(raw.cols), std::uint32_t(raw.rows)});
    } else if (test::data_required()) {
      ADD_FAILURE() << test::missing_data("tum-pairs/pair1");  // else the synthetic image only
    }
    for (const auto& [d, size] : images)
      for (const int radius : {1, 2, 3}) {
        TypedBuffer<float> in(ctx(), d.size(), "in"), out(ctx(), d.size(), "out");
        in.upload(d);
        out.poison();
        const BilateralConfig config{.radius = radius};
        Bilateral k(ctx(), config, reads);
        test::run_once(ctx(), [&](auto& s) { k.record(s, in, out, size); });
        ASSERT_EQ(k.last_kernel(), variant("slam/bilateral", reads));
        EXPECT_TRUE(test::all_close(out.download(), bilateral_cpu(d, size, config), 1e-6f, 1e-5f))
            << size.width << "x" << size.height << " radius " << radius;
      }
  }
}

TEST_F(GpuTest, IntensityMatchesReferenceAndOpenCv) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(variant("slam/intensity", reads));
    const auto c = random_rgba(kOdd.pixels(), 9);
    TypedBuffer<std::uint32_t> color(ctx(), c.size(), "colour");
    color.upload(c);
    Intensity k(ctx(), reads);
    for (std::uint32_t stride : {1u, 2u, 4u}) {
      const ImageSize out{kOdd.width / stride, kOdd.height / stride};
      TypedBuffer<float> intensity(ctx(), out.pixels(), "intensity");
      intensity.poison();
      test::run_once(ctx(), [&](auto& s) { k.record(s, color, intensity, kOdd, stride); });
      ASSERT_EQ(k.last_kernel(), variant("slam/intensity", reads));
      EXPECT_TRUE(test::all_close(intensity.download(), intensity_cpu(c, kOdd, stride), 1e-6f, 1e-5f)) << stride;
    }
    // Independent: OpenCV's RGB -> grey (same Rec. 601 weights, rounded to 8 bits).
    cv::Mat rgba(int(kOdd.height), int(kOdd.width), CV_8UC4, const_cast<std::uint32_t*>(c.data()));
    cv::Mat grey;
    cv::cvtColor(rgba, grey, cv::COLOR_RGBA2GRAY);
    const auto ours = intensity_cpu(c, kOdd, 1);
    for (std::size_t i = 0; i < ours.size(); ++i) ASSERT_NEAR(ours[i] * 255.0f, grey.data[i], 0.51f) << i;
  }
}

TEST_F(GpuTest, IntensityGradientMatchesReferenceAndSobel) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(variant("slam/intensity_gradient", reads));
    auto in = test::random_floats(kOdd.pixels(), 0.0f, 1.0f, 4);
    in[5 * kOdd.width + 7] = -1.0f;  // a hole, as in rendered maps
    TypedBuffer<float> intensity(ctx(), in.size(), "intensity");
    TypedBuffer<glm::vec4> gradient(ctx(), in.size(), "gradient");
    intensity.upload(in);
    gradient.poison();
    IntensityGradient k(ctx(), reads);
    test::run_once(ctx(), [&](auto& s) { k.record(s, intensity, gradient, kOdd); });
    ASSERT_EQ(k.last_kernel(), variant("slam/intensity_gradient", reads));
    const auto gpu = gradient.download();
    EXPECT_TRUE(test::all_close(gpu, intensity_gradient_cpu(in, kOdd), 1e-6f, 1e-5f));
    EXPECT_EQ(gpu[5 * kOdd.width + 8].w, 0.0f) << "a neighbour of the hole has no gradient";
    cv::Mat img(int(kOdd.height), int(kOdd.width), CV_32F, in.data()), gx, gy;
    cv::Sobel(img, gx, CV_32F, 1, 0, 3);
    cv::Sobel(img, gy, CV_32F, 0, 1, 3);
    for (int y = 1; y + 1 < int(kOdd.height); ++y)
      for (int x = 1; x + 1 < int(kOdd.width); ++x) {
        const auto& g = gpu[std::size_t(y) * kOdd.width + x];
        if (g.w == 0.0f) continue;
        ASSERT_NEAR(g.y, gx.at<float>(y, x) / 8.0f, 1e-5f);
        ASSERT_NEAR(g.z, gy.at<float>(y, x) / 8.0f, 1e-5f);
      }
  }
}

}  // namespace
}  // namespace semap::slam

// The whole network: a small FCN-shaped ResNet built in ONNX (every supported op, batch norm
// to fold, odd sizes) against the CPU reference layer by layer and against OpenCV's dnn on the
// same ONNX bytes; the memory plan; and the shipped model against OpenCV dnn when it exists.
#include "cnn/embedded_model.hpp"
#include "cnn/network.hpp"
#include "cnn/onnx_model.hpp"
#include "onnx_builder.hpp"
#include "support/compare.hpp"
#include "support/data.hpp"
#include "support/gpu_fixture.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

namespace semap::cnn {
namespace {

using test::GpuTest;
using test::OnnxBuilder;

// Stem, pool, a residual block, a down-sampling block with a 1×1 shortcut, two score layers
// joined by an FCN skip, two stride-2 transposed convolutions and a channel softmax.
std::string small_fcn(std::uint32_t h, std::uint32_t w) {
  OnnxBuilder b(3, h, w, 42);
  auto x = b.relu(b.batch_norm(b.conv("rgb", 3, 8, 7, 2, 3, false), 8));
  x = b.max_pool(x, 3, 2, 1);
  auto y = b.relu(b.batch_norm(b.conv(x, 8, 8, 3, 1, 1, false), 8));
  y = b.batch_norm(b.conv(y, 8, 8, 3, 1, 1, false), 8);
  const auto block1 = b.relu(b.add(y, x));
  auto z = b.relu(b.batch_norm(b.conv(block1, 8, 12, 3, 2, 1, false), 12));
  z = b.batch_norm(b.conv(z, 12, 12, 3, 1, 1, false), 12);
  const auto shortcut = b.batch_norm(b.conv(block1, 8, 12, 1, 2, 0, false), 12);
  const auto block2 = b.relu(b.add(z, shortcut));
  const auto up = b.conv_transpose(b.conv(block2, 12, 5, 1, 1, 0), 5, 5, 4, 2, 1);
  const auto skip = b.add(up, b.conv(block1, 8, 5, 1, 1, 0));
  b.output(b.softmax(b.conv_transpose(skip, 5, 5, 2, 2, 0), 1));
  return b.bytes();
}

std::vector<float> random_input(const TensorShape& s, std::uint32_t seed) {
  // A normalised image: random 8-bit RGB through the network's own input convention.
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> rgb(s.count());
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng());
  return preprocess_cpu(rgb, s.w, s.h);
}

std::vector<float> opencv_forward(const std::string& onnx, const std::string& input_name,
                                  const std::vector<float>& input, const TensorShape& s) {
  cv::dnn::Net net = cv::dnn::readNetFromONNX(onnx.data(), onnx.size());
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const int dims[4] = {1, int(s.c), int(s.h), int(s.w)};
  cv::Mat blob(4, dims, CV_32F, const_cast<float*>(input.data()));
  net.setInput(blob, input_name);
  cv::Mat out = net.forward();
  return std::vector<float>(out.ptr<float>(), out.ptr<float>() + out.total());
}

// Largest |a - b| over the largest |b|: the error relative to the output's range.
double max_relative_error(std::span<const float> a, std::span<const float> b) {
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    err = std::max(err, std::abs(double(a[i]) - b[i]));
    scale = std::max(scale, std::abs(double(b[i])));
  }
  return err / std::max(scale, 1e-30);
}

double argmax_agreement(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
  return double(same) / double(a.size());
}

TEST_F(GpuTest, SmallFcnMatchesCpuReferenceLayerByLayer) {
  const std::string onnx = small_fcn(47, 63);
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  ASSERT_EQ(model.layers.size(), 12u);  // batch norms folded, ReLUs and two adds fused
  const auto x = random_input(model.input_shape(), 1);
  const auto expected = network_cpu(model, x);
  for (bool texels : {true, false}) {  // activations through texel buffers, and the storage path
    SCOPED_TRACE(texels ? "texel buffers" : "storage buffers");
    Network net(ctx(), model, {.reuse_memory = false, .texel_buffers = texels});
    if (texels) {
      EXPECT_GT(net.texel_layers(), 0u);
    } else {
      EXPECT_EQ(net.texel_layers(), 0u);
    }
    const auto prob = net.run(x);
    for (const auto& l : model.layers) {
      SCOPED_TRACE(l.name + " (" + op_name(l.op) + ")");
      const auto& want = expected[static_cast<std::size_t>(l.output)];
      EXPECT_TRUE(test::all_close(net.download(l.output), want, 1e-4f, 1e-4f));
    }
    EXPECT_EQ(model.output_shape(), (TensorShape{5, 24, 32}));
    EXPECT_TRUE(test::all_close(prob, expected[static_cast<std::size_t>(model.output)], 1e-5f, 1e-4f));
  }
}

TEST_F(GpuTest, FirstDifferenceNamesTheFirstLayerThatDiffers) {
  const std::string onnx = small_fcn(31, 37);
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  const auto x = random_input(model.input_shape(), 7);
  Network net(ctx(), model, {.reuse_memory = false});
  EXPECT_FALSE(net.first_difference(x).has_value());
  // A reference whose fifth layer has another bias for channel 2: that layer is named, at
  // channel 2, though every later layer differs too.
  Model other = model;
  ASSERT_EQ(other.layers[4].op, LayerOp::conv);
  other.layers[4].bias[2] += 0.5f;
  const auto d = net.first_difference(x, 1e-4f, 1e-3f, &other);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->layer, model.layers[4].name);
  EXPECT_EQ(d->channel, 2u);
  EXPECT_NEAR(d->cpu - d->gpu, 0.5f, 0.5f);  // ReLU may clip part of the shift
  Network planned(ctx(), model);
  EXPECT_THROW(planned.first_difference(x), std::logic_error);
}

TEST_F(GpuTest, SmallFcnMatchesOpenCvDnnWithPlannedMemory) {
  const std::string onnx = small_fcn(47, 63);
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  const auto x = random_input(model.input_shape(), 2);
  Network net(ctx(), model);
  EXPECT_LT(net.arena_bytes(), net.unplanned_bytes() / 2) << "lifetime planning should reuse memory";
  const auto prob = net.run(x);
  const auto labels = net.labels().download();
  const auto ref = opencv_forward(onnx, "rgb", x, model.input_shape());
  ASSERT_EQ(ref.size(), prob.size());
  EXPECT_LE(max_relative_error(prob, ref), 1e-4);
  EXPECT_TRUE(test::all_close(prob, ref, 1e-5f, 1e-4f));
  const auto ref_labels = argmax_cpu(ref, model.output_shape());
  EXPECT_GE(argmax_agreement(labels, ref_labels), 0.999);
}

TEST_F(GpuTest, HalfWeightsStayCloseToFp32) {
  const std::string onnx = small_fcn(47, 63);
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  const auto x = random_input(model.input_shape(), 6);
  Network net(ctx(), model, {.half_weights = true});
  const auto prob = net.run(x);
  const auto ref = network_cpu(model, x)[static_cast<std::size_t>(model.output)];
  const double err = max_relative_error(prob, ref);
  const double agree = argmax_agreement(net.labels().download(), argmax_cpu(ref, model.output_shape()));
  std::printf("fp16 weights: max relative error %.3g, argmax agreement %.4f\n", err, agree);
  RecordProperty("fp16_max_relative_error", std::to_string(err));
  RecordProperty("fp16_argmax_agreement", std::to_string(agree));
  EXPECT_GT(err, 0.0) << "fp16 weights should change the result a little";
  EXPECT_LE(err, 1e-2);
  EXPECT_GE(agree, 0.98);
}

TEST_F(GpuTest, StandaloneReluPoolAndReluAfterTransposedConvMatchOpenCv) {
  // A ReLU on the graph input (no producer to fuse into), a 2×2 max pool, a ReLU fused into a
  // transposed convolution, an add of two branches that are both read elsewhere, no softmax.
  OnnxBuilder b(3, 26, 34, 9);
  const auto r = b.relu("rgb");
  const auto p = b.max_pool(r, 2, 2, 0);
  const auto c = b.conv(p, 3, 6, 3, 1, 1);
  const auto u = b.relu(b.conv_transpose(c, 6, 4, 2, 2, 0));
  const auto s = b.conv(r, 3, 4, 1, 1, 0);
  const auto sum = b.add(u, s);
  b.output(b.add(sum, u));
  const std::string onnx = b.bytes();
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  EXPECT_EQ(model.layers[0].op, LayerOp::relu);
  const auto x = random_input(model.input_shape(), 8);
  Network net(ctx(), model);
  const auto y = net.run(x);
  EXPECT_TRUE(test::all_close(y, network_cpu(model, x)[static_cast<std::size_t>(model.output)], 1e-4f, 1e-4f));
  const auto ref = opencv_forward(onnx, "rgb", x, model.input_shape());
  ASSERT_EQ(ref.size(), y.size());
  EXPECT_LE(max_relative_error(y, ref), 1e-4);
}

TEST_F(GpuTest, PlannedAndUnplannedMemoryGiveTheSameResult) {
  const std::string onnx = small_fcn(31, 45);
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  const auto x = random_input(model.input_shape(), 3);
  Network planned(ctx(), model), separate(ctx(), model, {.reuse_memory = false});
  EXPECT_TRUE(test::all_equal<float>(planned.run(x), separate.run(x)));
}

TEST_F(GpuTest, Rgb8InputGoesThroughTheNormalisationKernel) {
  const std::string onnx = small_fcn(31, 37);
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  const auto& s = model.input_shape();
  std::vector<std::uint8_t> rgb(std::size_t{s.w} * s.h * 3);
  std::mt19937 rng(4);
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng());
  const auto expected = network_cpu(model, preprocess_cpu(rgb, s.w, s.h));
  for (bool texels : {true, false}) {
    SCOPED_TRACE(texels ? "texel buffers" : "storage buffers");
    Network net(ctx(), model, {.timed_layers = true, .texel_buffers = texels});
    net.rgb8().write(std::as_bytes(std::span(rgb)));
    gpu::CommandStream stream(ctx(), 0, 32);
    stream.begin();
    net.record_from_rgb8(stream);
    stream.submit();
    stream.wait();
    EXPECT_TRUE(test::all_close(net.download(model.output), expected[static_cast<std::size_t>(model.output)], 1e-5f,
                                1e-4f));
    if (!stream.timings().empty()) {
      EXPECT_EQ(stream.timings().size(), model.layers.size() + 2);
    }
  }
}

// The GPU variant of tools/train: 256-channel layers whose weight blocks exceed a uniform
// buffer, so the storage-buffer kernels run at full size.
TEST_F(GpuTest, LargeArchitectureMatchesOpenCvDnn) {
  const std::string onnx = test::lowres_net_onnx(64, {64, 128, 256}, {2, 2, 3}, 11);
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  EXPECT_EQ(model.output_shape(), (TensorShape{14, 30, 40}));
  const auto x = random_input(model.input_shape(), 12);
  Network net(ctx(), model);
  const auto prob = net.run(x);
  const auto ref = opencv_forward(onnx, "rgb", x, model.input_shape());
  ASSERT_EQ(ref.size(), prob.size());
  EXPECT_LE(max_relative_error(prob, ref), 1e-4);
  EXPECT_GE(argmax_agreement(net.labels().download(), argmax_cpu(ref, model.output_shape())), 0.999);
}

std::filesystem::path shipped_model_path() {
  const char* root = std::getenv("SEMAP_SOURCE_DIR");
  return std::filesystem::path(root ? root : SEMAP_TEST_SOURCE_DIR) / "engine/cnn/models/lowres_net.onnx";
}

TEST_F(GpuTest, ShippedModelMatchesOpenCvDnn) {
  const auto path = shipped_model_path();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shipped model at " << path << " (tools/train exports it)";
  std::ifstream f(path, std::ios::binary);
  const std::string onnx((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  EXPECT_EQ(model.input_shape(), (TensorShape{3, 240, 320}));
  EXPECT_EQ(model.output_shape(), (TensorShape{14, 30, 40}));
  const auto x = random_input(model.input_shape(), 5);
  Network net(ctx(), model);
  const auto prob = net.run(x);
  const auto ref = opencv_forward(onnx, model.tensor_names[static_cast<std::size_t>(model.input)], x,
                                  model.input_shape());
  ASSERT_EQ(ref.size(), prob.size());
  const double err = max_relative_error(prob, ref);
  const double agree = argmax_agreement(net.labels().download(), argmax_cpu(ref, model.output_shape()));
  RecordProperty("max_relative_error", std::to_string(err));
  RecordProperty("argmax_agreement", std::to_string(agree));
  EXPECT_LE(err, 1e-4);
  EXPECT_GE(agree, 0.999);
  if (!embedded_model_bytes().empty()) {
    EXPECT_EQ(embedded_model_bytes().size(), onnx.size());
  }
  // The storage-buffer kernels everywhere (the path for devices with small texel limits): the
  // same bounds, and the same classes as the texel path but where two scores nearly tie.
  Network storage(ctx(), model, {.texel_buffers = false});
  EXPECT_EQ(storage.texel_layers(), 0u);
  if (ctx().limits().maxTexelBufferElements >= model.input_shape().count()) {
    // Every convolution, transposed convolution and pool reads through texel buffers here, and
    // every add or ReLU layer of 4n values.
    const auto reads = [&](const Layer& l) {
      return l.op == LayerOp::conv || l.op == LayerOp::conv_transpose || l.op == LayerOp::max_pool ||
             ((l.op == LayerOp::add || l.op == LayerOp::relu) && model.shape(l.output).count() % 4 == 0);
    };
    EXPECT_EQ(net.texel_layers(), std::size_t(std::count_if(model.layers.begin(), model.layers.end(), reads)));
  }
  const auto prob_s = storage.run(x);
  const double err_s = max_relative_error(prob_s, ref);
  const auto labels_s = storage.labels().download();
  const double agree_s = argmax_agreement(labels_s, argmax_cpu(ref, model.output_shape()));
  EXPECT_LE(err_s, 1e-4);
  EXPECT_GE(agree_s, 0.999);
  std::printf("shipped model: texel buffers max relative error %.3g, argmax agreement %.5f; storage buffers %.3g, "
              "%.5f; argmax identical between the two on %.5f of cells\n",
              err, agree, err_s, agree_s, argmax_agreement(labels_s, net.labels().download()));
  // The fp16-weight option on the same input: its accuracy cost, reported.
  Network half(ctx(), model, {.half_weights = true});
  const auto prob16 = half.run(x);
  const double err16 = max_relative_error(prob16, ref);
  const double agree16 = argmax_agreement(half.labels().download(), argmax_cpu(ref, model.output_shape()));
  std::printf("shipped model: fp32 max relative error %.3g, argmax agreement %.5f; fp16 weights %.3g, %.5f\n", err,
              agree, err16, agree16);
  EXPECT_GE(agree16, 0.98);
}

// The shipped model on a real frame (TUM fr1, 640×480 brought to the network's 320×240 the way a
// frame source does it: area resampling), through the default kernels (Winograd F(4×4, 3×3) for
// the 3×3 stride-1 layers), F(2×2, 3×3) and the direct kernels everywhere, each against OpenCV
// dnn on the same bytes. Random noise (the test above) gives activations of another kind.
TEST_F(GpuTest, ShippedModelOnARealFrameMatchesOpenCvDnnWithEveryKernelChoice) {
  SEMAP_NEEDS_DATA("tum-pairs/pair1/img_prev.png");
  const auto path = shipped_model_path();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shipped model at " << path << " (tools/train exports it)";
  std::ifstream f(path, std::ios::binary);
  const std::string onnx((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const Model model = parse_onnx(std::as_bytes(std::span(onnx.data(), onnx.size())));
  const auto image = (test::data_dir() / "tum-pairs/pair1/img_prev.png").string();
  cv::Mat bgr = cv::imread(image, cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty()) << "cannot read " << image;
  cv::Mat small, rgb;
  cv::resize(bgr, small, cv::Size(int(model.input_shape().w), int(model.input_shape().h)), 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, rgb, cv::COLOR_BGR2RGB);
  ASSERT_TRUE(rgb.isContinuous());
  const auto x = preprocess_cpu(std::span<const std::uint8_t>(rgb.data, rgb.total() * 3), model.input_shape().w,
                                model.input_shape().h);
  const auto ref = opencv_forward(onnx, model.tensor_names[static_cast<std::size_t>(model.input)], x, model.input_shape());
  const auto ref_labels = argmax_cpu(ref, model.output_shape());
  std::vector<std::uint32_t> direct_labels;
  for (std::uint32_t tile : {0u, 2u, 4u}) {
    SCOPED_TRACE(::testing::Message() << "winograd_tile " << tile);
    Network net(ctx(), model, {.winograd_tile = tile});
    const auto prob = net.run(x);
    ASSERT_EQ(ref.size(), prob.size());
    const auto labels = net.labels().download();
    const double err = max_relative_error(prob, ref);
    const double agree = argmax_agreement(labels, ref_labels);
    std::printf("real frame, winograd_tile %u: max relative error %.3g, argmax agreement %.5f\n", tile, err, agree);
    RecordProperty("real_frame_error_winograd" + std::to_string(tile), std::to_string(err));
    EXPECT_LE(err, 1e-4);
    EXPECT_GE(agree, 0.999);
    if (tile == 0) direct_labels = labels;
    else std::printf("  argmax identical to the direct kernels on %.5f of cells\n", argmax_agreement(labels, direct_labels));
  }
}

}  // namespace
}  // namespace semap::cnn

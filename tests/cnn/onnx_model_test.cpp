// ONNX import: shapes, batch-norm folding, ReLU / Add fusion, and a clear error naming the node
// for every op, attribute or shape the engine does not run.
#include "cnn/onnx_model.hpp"
#include "onnx_builder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace semap::cnn {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using test::OnnxBuilder;

Model parse(const OnnxBuilder& b) {
  const std::string bytes = b.bytes();
  return parse_onnx(std::as_bytes(std::span(bytes.data(), bytes.size())));
}

// Error text of parsing b, "" if it parsed.
std::string error_of(const OnnxBuilder& b) {
  try {
    parse(b);
  } catch (const UnsupportedModel& e) {
    return e.what();
  }
  return "";
}

TEST(OnnxModel, ShapesFollowTheAttributes) {
  OnnxBuilder b(3, 47, 63, 1);
  auto x = b.conv("rgb", 3, 8, 7, 2, 3);
  x = b.max_pool(x, 3, 2, 1);
  x = b.conv_transpose(x, 8, 5, 4, 2, 1);
  x = b.conv_transpose(x, 5, 4, 2, 2, 0);
  b.output(x);
  const Model m = parse(b);
  ASSERT_EQ(m.layers.size(), 4u);
  EXPECT_EQ(m.input_shape(), (TensorShape{3, 47, 63}));
  EXPECT_EQ(m.shape(m.layers[0].output), (TensorShape{8, 24, 32}));
  EXPECT_EQ(m.shape(m.layers[1].output), (TensorShape{8, 12, 16}));
  EXPECT_EQ(m.shape(m.layers[2].output), (TensorShape{5, 24, 32}));
  EXPECT_EQ(m.output_shape(), (TensorShape{4, 48, 64}));
  EXPECT_DOUBLE_EQ(m.flops(), 2.0 * 8 * 24 * 32 * 3 * 49 + 2.0 * 8 * 12 * 16 * 5 * 16 + 2.0 * 5 * 24 * 32 * 4 * 4);
}

TEST(OnnxModel, BatchNormIsFoldedIntoTheConv) {
  OnnxBuilder b(2, 5, 5, 2);
  const auto c = b.conv("rgb", 2, 3, 1, 1, 0);
  const auto y = b.batch_norm(c, 3);
  b.output(y);
  const auto& g = b.proto().graph();
  const Model m = parse(b);
  ASSERT_EQ(m.layers.size(), 1u);
  // Independent check of channel 1 at input (1, 2): conv, then the batch norm formula.
  auto init = [&](int i) {
    const auto& raw = g.initializer(i).raw_data();
    std::vector<float> v(raw.size() / 4);
    std::memcpy(v.data(), raw.data(), raw.size());
    return v;
  };
  const auto w = init(0), bias = init(1), scale = init(2), shift = init(3), mean = init(4), var = init(5);
  const float x0 = 0.7f, x1 = -1.3f;
  const float conv = w[1 * 2 + 0] * x0 + w[1 * 2 + 1] * x1 + bias[1];
  const float bn = (conv - mean[1]) * scale[1] / std::sqrt(var[1] + 1e-5f) + shift[1];
  const auto& l = m.layers[0];
  const float folded = l.weights[2] * x0 + l.weights[3] * x1 + l.bias[1];
  EXPECT_NEAR(folded, bn, 1e-5f);
}

TEST(OnnxModel, ReluAndResidualAddAreFusedAndTheConvMovesAfterItsResidual) {
  OnnxBuilder b(4, 9, 11, 3);
  auto a = b.relu(b.batch_norm(b.conv("rgb", 4, 6, 3, 2, 1), 6));
  auto main = b.batch_norm(b.conv(a, 6, 6, 3, 1, 1), 6);
  auto shortcut = b.batch_norm(b.conv("rgb", 4, 6, 1, 2, 0), 6);  // after `main` in node order
  auto y = b.relu(b.add(main, shortcut));
  b.output(y);
  const Model m = parse(b);
  ASSERT_EQ(m.layers.size(), 3u);
  EXPECT_TRUE(m.layers[0].relu);
  EXPECT_EQ(m.layers[1].inputs.size(), 1u);  // the shortcut conv now runs second
  ASSERT_EQ(m.layers[2].inputs.size(), 2u);  // the main conv takes the residual
  EXPECT_EQ(m.layers[2].inputs[1], m.layers[1].output);
  EXPECT_TRUE(m.layers[2].relu);
  EXPECT_EQ(m.output, m.layers[2].output);
}

TEST(OnnxModel, AddOfTwoReadTensorsStaysALayer) {
  OnnxBuilder b(4, 9, 11, 4);
  auto c = b.conv("rgb", 4, 4, 3, 1, 1);
  auto s = b.add(c, "rgb");
  auto t = b.add(s, c);  // c is read twice: it cannot absorb the first add
  b.output(t);
  const Model m = parse(b);
  ASSERT_EQ(m.layers.size(), 3u);
  EXPECT_EQ(m.layers[1].op, LayerOp::add);
}

TEST(OnnxModel, UnsupportedOpNamesTheNodeAndOp) {
  OnnxBuilder b(3, 8, 8, 5);
  auto c = b.conv("rgb", 3, 4, 3, 1, 1);
  b.node("Sigmoid", {c}, "gate");
  b.output("gate");
  EXPECT_THAT(error_of(b), AllOf(HasSubstr("gate_node"), HasSubstr("Sigmoid"), HasSubstr("not supported")));
}

TEST(OnnxModel, UnsupportedAttributesAndShapesNameTheNode) {
  {
    OnnxBuilder b(3, 8, 8, 6);
    auto c = b.conv("rgb", 3, 4, 3, 1, 1);
    OnnxBuilder::ints(*b.proto().mutable_graph()->mutable_node(0), "dilations", {2, 2});
    b.output(c);
    EXPECT_THAT(error_of(b), AllOf(HasSubstr(c + "_node"), HasSubstr("Conv"), HasSubstr("dilation")));
  }
  {
    OnnxBuilder b(3, 8, 8, 6);
    auto c = b.conv("rgb", 3, 4, 3, 1, 1);
    auto* pads = b.proto().mutable_graph()->mutable_node(0)->mutable_attribute(2);
    pads->set_ints(2, 0);
    b.output(c);
    EXPECT_THAT(error_of(b), AllOf(HasSubstr("Conv"), HasSubstr("symmetric")));
  }
  {
    OnnxBuilder b(4, 8, 8, 6);
    auto c = b.conv("rgb", 4, 4, 3, 1, 1);
    OnnxBuilder::integer(*b.proto().mutable_graph()->mutable_node(0), "group", 2);
    b.output(c);
    EXPECT_THAT(error_of(b), HasSubstr("grouped"));
  }
  {
    OnnxBuilder b(3, 8, 8, 6);
    b.output(b.softmax(b.conv("rgb", 3, 4, 1, 1, 0), -1));
    EXPECT_THAT(error_of(b), AllOf(HasSubstr("Softmax"), HasSubstr("axis")));
  }
  {
    OnnxBuilder b(3, 8, 8, 6);
    auto a = b.conv("rgb", 3, 4, 3, 1, 1);
    auto s = b.conv("rgb", 3, 4, 3, 2, 1);
    b.output(b.add(a, s));
    EXPECT_THAT(error_of(b), AllOf(HasSubstr("Add"), HasSubstr("shape")));
  }
  {
    OnnxBuilder b(3, 8, 8, 6);
    auto c = b.conv("rgb", 5, 4, 3, 1, 1);  // weights for 5 input channels
    b.output(c);
    EXPECT_THAT(error_of(b), AllOf(HasSubstr(c + "_node"), HasSubstr("input channels")));
  }
  {
    OnnxBuilder b(3, 8, 8, 6);
    auto p = b.max_pool("rgb", 3, 2, 1);
    OnnxBuilder::integer(*b.proto().mutable_graph()->mutable_node(0), "ceil_mode", 1);
    b.output(p);
    EXPECT_THAT(error_of(b), AllOf(HasSubstr("MaxPool"), HasSubstr("ceil_mode")));
  }
  {
    OnnxBuilder b(3, 8, 8, 6);
    b.output(b.batch_norm("rgb", 3));  // no conv to fold into
    EXPECT_THAT(error_of(b), AllOf(HasSubstr("BatchNormalization"), HasSubstr("folded")));
  }
}

TEST(OnnxModel, GarbageIsAnError) {
  const std::string junk = "definitely not a protobuf \x01\x02\x03";
  EXPECT_THROW(parse_onnx(std::as_bytes(std::span(junk.data(), junk.size()))), UnsupportedModel);
  EXPECT_THROW(load_onnx("/nonexistent/model.onnx"), std::runtime_error);
}

}  // namespace
}  // namespace semap::cnn

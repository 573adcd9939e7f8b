#include "onnx_builder.hpp"

namespace semap::test {

OnnxBuilder::OnnxBuilder(std::uint32_t c, std::uint32_t h, std::uint32_t w, std::uint32_t seed, std::string input)
    : rng_(seed) {
  model_.set_ir_version(7);
  model_.set_producer_name("semap tests");
  auto* opset = model_.add_opset_import();
  opset->set_domain("");
  opset->set_version(13);
  graph_ = model_.mutable_graph();
  graph_->set_name("test");
  auto* in = graph_->add_input();
  in->set_name(input);
  auto* type = in->mutable_type()->mutable_tensor_type();
  type->set_elem_type(onnx::TensorProto::FLOAT);
  for (std::int64_t d : {std::int64_t{1}, std::int64_t{c}, std::int64_t{h}, std::int64_t{w}})
    type->mutable_shape()->add_dim()->set_dim_value(d);
}

std::string OnnxBuilder::initializer(std::vector<std::int64_t> dims, float lo, float hi) {
  auto* t = graph_->add_initializer();
  const std::string name = fresh("w");
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  std::size_t n = 1;
  for (auto d : dims) {
    t->add_dims(d);
    n *= static_cast<std::size_t>(d);
  }
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<float> v(n);
  for (auto& x : v) x = u(rng_);
  t->set_raw_data(v.data(), n * sizeof(float));
  return name;
}

void OnnxBuilder::ints(onnx::NodeProto& n, const std::string& name, std::vector<std::int64_t> v) {
  auto* a = n.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INTS);
  for (auto x : v) a->add_ints(x);
}

void OnnxBuilder::integer(onnx::NodeProto& n, const std::string& name, std::int64_t v) {
  auto* a = n.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(v);
}

onnx::NodeProto& OnnxBuilder::node(const std::string& op, std::vector<std::string> inputs, const std::string& output) {
  auto* n = graph_->add_node();
  n->set_op_type(op);
  n->set_name(output + "_node");
  for (auto& i : inputs) n->add_input(i);
  n->add_output(output);
  return *n;
}

std::string OnnxBuilder::conv(const std::string& x, std::uint32_t in_c, std::uint32_t out_c, std::uint32_t k,
                              std::uint32_t stride, std::uint32_t pad, bool bias) {
  const float r = 1.5f / std::sqrt(float(in_c * k * k));  // keeps activations O(1) through depth
  std::vector<std::string> in{x, initializer({out_c, in_c, k, k}, -r, r)};
  if (bias) in.push_back(initializer({out_c}, -0.2f, 0.2f));
  const std::string out = fresh("conv");
  auto& n = node("Conv", in, out);
  ints(n, "kernel_shape", {k, k});
  ints(n, "strides", {stride, stride});
  ints(n, "pads", {pad, pad, pad, pad});
  return out;
}

std::string OnnxBuilder::batch_norm(const std::string& x, std::uint32_t c) {
  const std::string out = fresh("bn");
  auto& n = node("BatchNormalization",
                 {x, initializer({c}, 0.5f, 1.5f), initializer({c}, -0.3f, 0.3f), initializer({c}, -0.3f, 0.3f),
                  initializer({c}, 0.5f, 2.0f)},
                 out);
  auto* eps = n.add_attribute();
  eps->set_name("epsilon");
  eps->set_type(onnx::AttributeProto::FLOAT);
  eps->set_f(1e-5f);
  return out;
}

std::string OnnxBuilder::relu(const std::string& x) {
  const std::string out = fresh("relu");
  node("Relu", {x}, out);
  return out;
}

std::string OnnxBuilder::max_pool(const std::string& x, std::uint32_t k, std::uint32_t stride, std::uint32_t pad) {
  const std::string out = fresh("pool");
  auto& n = node("MaxPool", {x}, out);
  ints(n, "kernel_shape", {k, k});
  ints(n, "strides", {stride, stride});
  ints(n, "pads", {pad, pad, pad, pad});
  return out;
}

std::string OnnxBuilder::add(const std::string& a, const std::string& b) {
  const std::string out = fresh("add");
  node("Add", {a, b}, out);
  return out;
}

std::string OnnxBuilder::conv_transpose(const std::string& x, std::uint32_t in_c, std::uint32_t out_c, std::uint32_t k,
                                        std::uint32_t stride, std::uint32_t pad, bool bias) {
  const float r = 1.5f / std::sqrt(float(in_c * k * k / (stride * stride)));
  std::vector<std::string> in{x, initializer({in_c, out_c, k, k}, -r, r)};
  if (bias) in.push_back(initializer({out_c}, -0.2f, 0.2f));
  const std::string out = fresh("up");
  auto& n = node("ConvTranspose", in, out);
  ints(n, "kernel_shape", {k, k});
  ints(n, "strides", {stride, stride});
  ints(n, "pads", {pad, pad, pad, pad});
  return out;
}

std::string OnnxBuilder::softmax(const std::string& x, std::int64_t axis) {
  const std::string out = fresh("prob");
  integer(node("Softmax", {x}, out), "axis", axis);
  return out;
}

void OnnxBuilder::output(const std::string& name) {
  auto* o = graph_->add_output();
  o->set_name(name);
  auto* type = o->mutable_type()->mutable_tensor_type();
  type->set_elem_type(onnx::TensorProto::FLOAT);
  type->mutable_shape();  // rank unknown, but present: OpenCV's importer requires a shape field
}

std::string OnnxBuilder::bytes() const { return model_.SerializeAsString(); }

// tools/train/lowres_net.py LowResNet(stem, widths, blocks), as exported: BN after every conv.
std::string lowres_net_onnx(std::uint32_t stem, std::array<std::uint32_t, 3> widths, std::array<int, 3> blocks,
                            std::uint32_t seed) {
  OnnxBuilder b(3, 240, 320, seed);
  auto conv_bn = [&](const std::string& x, std::uint32_t cin, std::uint32_t cout, std::uint32_t k, std::uint32_t s) {
    return b.batch_norm(b.conv(x, cin, cout, k, s, k / 2, false), cout);
  };
  auto block = [&](const std::string& x, std::uint32_t cin, std::uint32_t cout, std::uint32_t s) {
    auto y = b.relu(conv_bn(x, cin, cout, 3, s));
    y = conv_bn(y, cout, cout, 3, 1);
    const auto sc = (s != 1 || cin != cout) ? conv_bn(x, cin, cout, 1, s) : x;
    return b.relu(b.add(y, sc));
  };
  auto x = b.max_pool(b.relu(conv_bn("rgb", 3, stem, 7, 2)), 3, 2, 1);
  std::uint32_t c = stem;
  std::string f[3];
  for (int st = 0; st < 3; ++st) {
    for (int i = 0; i < blocks[st]; ++i) {
      x = block(x, c, widths[st], (st > 0 && i == 0) ? 2 : 1);
      c = widths[st];
    }
    f[st] = x;
  }
  // export_onnx.py folds up_bn into this ConvTranspose: a transposed conv with bias.
  const auto up_f = b.conv_transpose(f[2], widths[2], widths[1], 4, 2, 1, true);
  const auto fused = b.relu(b.add(f[1], up_f));
  const auto score8 = b.conv(fused, widths[1], 14, 1, 1, 0);
  const auto up_s = b.conv_transpose(b.conv(f[2], widths[2], 14, 1, 1, 0), 14, 14, 4, 2, 1, false);
  b.output(b.softmax(b.add(score8, up_s), 1));
  return b.bytes();
}

}  // namespace semap::test

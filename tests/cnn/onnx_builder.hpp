// Builds small ONNX models in memory with ONNX's protobuf classes (random weights from a fixed
// seed), so the tests need no model files: every supported op, batch norm to fold, and
// unsupported ops / attributes for the error paths.
#pragma once

#include <onnx/onnx_pb.h>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace semap::test {

class OnnxBuilder {
public:
  OnnxBuilder(std::uint32_t c, std::uint32_t h, std::uint32_t w, std::uint32_t seed, std::string input = "rgb");

  std::string conv(const std::string& x, std::uint32_t in_c, std::uint32_t out_c, std::uint32_t k, std::uint32_t stride,
                   std::uint32_t pad, bool bias = true);
  std::string batch_norm(const std::string& x, std::uint32_t c);
  std::string relu(const std::string& x);
  std::string max_pool(const std::string& x, std::uint32_t k, std::uint32_t stride, std::uint32_t pad);
  std::string add(const std::string& a, const std::string& b);
  std::string conv_transpose(const std::string& x, std::uint32_t in_c, std::uint32_t out_c, std::uint32_t k,
                             std::uint32_t stride, std::uint32_t pad, bool bias = true);
  std::string softmax(const std::string& x, std::int64_t axis = 1);

  // A raw node (for ops the engine rejects); the caller adds attributes.
  onnx::NodeProto& node(const std::string& op, std::vector<std::string> inputs, const std::string& output);
  std::string initializer(std::vector<std::int64_t> dims, float lo, float hi);
  static void ints(onnx::NodeProto& n, const std::string& name, std::vector<std::int64_t> v);
  static void integer(onnx::NodeProto& n, const std::string& name, std::int64_t v);

  void output(const std::string& name);
  std::string bytes() const;
  onnx::ModelProto& proto() { return model_; }

private:
  std::string fresh(const std::string& stem) { return stem + "_" + std::to_string(counter_++); }
  onnx::ModelProto model_;
  onnx::GraphProto* graph_;
  std::mt19937 rng_;
  int counter_ = 0;
};

// tools/train/lowres_net.py LowResNet(stem, widths, blocks) at 320×240 with random weights, in
// the form export_onnx.py writes (a batch norm after every conv, the one after the feature
// up-sampling folded into its ConvTranspose): "small" is (24, {32, 64, 128}, {1, 1, 2}),
// "large" (64, {64, 128, 256}, {2, 2, 3}).
std::string lowres_net_onnx(std::uint32_t stem, std::array<std::uint32_t, 3> widths, std::array<int, 3> blocks,
                            std::uint32_t seed = 7);

}  // namespace semap::test

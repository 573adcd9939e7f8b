#include "cnn/model.hpp"

#include <stdexcept>

namespace semap::cnn {

const char* op_name(LayerOp op) {
  switch (op) {
    case LayerOp::conv: return "conv";
    case LayerOp::conv_transpose: return "conv_transpose";
    case LayerOp::max_pool: return "max_pool";
    case LayerOp::add: return "add";
    case LayerOp::relu: return "relu";
    case LayerOp::softmax: return "softmax";
  }
  return "?";
}

std::uint32_t conv_out_size(std::uint32_t n, std::uint32_t kernel, std::uint32_t stride, std::uint32_t pad) {
  if (n + 2 * pad < kernel) throw std::invalid_argument("window larger than the padded input");
  return (n + 2 * pad - kernel) / stride + 1;
}

std::uint32_t conv_transpose_out_size(std::uint32_t n, std::uint32_t kernel, std::uint32_t stride,
                                      std::uint32_t pad) {
  const std::int64_t out = std::int64_t{n - 1} * stride + kernel - 2 * std::int64_t{pad};
  if (out <= 0) throw std::invalid_argument("transposed convolution crops everything");
  return static_cast<std::uint32_t>(out);
}

double Model::flops() const {
  double total = 0;
  for (const auto& l : layers) {
    if (l.op == LayerOp::conv) {
      const auto& in = shape(l.inputs[0]);
      const auto& out = shape(l.output);
      total += 2.0 * double(out.count()) * in.c * l.kernel * l.kernel;
    } else if (l.op == LayerOp::conv_transpose) {
      const auto& in = shape(l.inputs[0]);
      const auto& out = shape(l.output);
      total += 2.0 * double(in.count()) * out.c * l.kernel * l.kernel;
    }
  }
  return total;
}

std::size_t Model::parameter_count() const {
  std::size_t n = 0;
  for (const auto& l : layers) n += l.weights.size() + l.bias.size();
  return n;
}

}  // namespace semap::cnn

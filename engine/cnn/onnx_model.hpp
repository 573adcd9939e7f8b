// Reads an ONNX model (ONNX's own protobuf classes, Debian's libonnx) into a Model: batch norm
// folded into the preceding convolution, ReLU and Add fused into the layer that produces their
// input where exact. Supported: Conv (square kernel, equal strides, symmetric pads, group 1,
// dilation 1), BatchNormalization (after a Conv), Relu, MaxPool (no ceil mode), Add (equal
// shapes), ConvTranspose (square kernel, group 1, no output padding), Softmax (channel axis).
// Anything else is an UnsupportedModel error naming the node, its op and what is wrong.
#pragma once

#include "cnn/model.hpp"

#include <cstddef>
#include <filesystem>
#include <span>
#include <stdexcept>

namespace semap::cnn {

class UnsupportedModel : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

Model parse_onnx(std::span<const std::byte> bytes);
Model load_onnx(const std::filesystem::path& path);

}  // namespace semap::cnn

// The shipped Low-Res Net (engine/cnn/models/lowres_net.onnx), embedded into the library at
// build time when the file exists, so `semap` needs no model file at run time.
#pragma once

#include "cnn/model.hpp"

#include <cstddef>
#include <filesystem>
#include <span>

namespace semap::cnn {

// The ONNX bytes; empty when the library was built without the model file.
std::span<const std::byte> embedded_model_bytes();
// The shipped model, or the given .onnx file when `path` is not empty. Throws when neither exists.
Model load_model(const std::filesystem::path& path = {});

}  // namespace semap::cnn

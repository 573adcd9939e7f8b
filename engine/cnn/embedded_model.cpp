#include "cnn/embedded_model.hpp"

#include "cnn/onnx_model.hpp"

#include <stdexcept>

#ifdef SEMAP_CNN_MODEL_FILE
// The assembler copies the file's bytes into .rodata (the build re-runs when the file changes).
asm(".section .rodata\n"
    ".balign 16\n"
    ".global semap_cnn_model_begin\n"
    "semap_cnn_model_begin:\n"
    ".incbin \"" SEMAP_CNN_MODEL_FILE "\"\n"
    ".global semap_cnn_model_end\n"
    "semap_cnn_model_end:\n"
    ".previous\n");
extern "C" const unsigned char semap_cnn_model_begin[];
extern "C" const unsigned char semap_cnn_model_end[];
#endif

namespace semap::cnn {

std::span<const std::byte> embedded_model_bytes() {
#ifdef SEMAP_CNN_MODEL_FILE
  return {reinterpret_cast<const std::byte*>(semap_cnn_model_begin),
          static_cast<std::size_t>(semap_cnn_model_end - semap_cnn_model_begin)};
#else
  return {};
#endif
}

Model load_model(const std::filesystem::path& path) {
  if (!path.empty()) return load_onnx(path);
  const auto bytes = embedded_model_bytes();
  if (bytes.empty())
    throw std::runtime_error("no model: this build has no embedded engine/cnn/models/lowres_net.onnx; pass an .onnx file");
  return parse_onnx(bytes);
}

}  // namespace semap::cnn

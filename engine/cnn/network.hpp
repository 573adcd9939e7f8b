// The Low-Res Net on Vulkan: one driver per layer, every activation in one arena buffer with
// offsets planned by tensor lifetime (a tensor's bytes are reused once its last reader has
// run), weights in persistent buffers, and the whole forward pass recorded into one stream
// (one submission), each layer a timed stage when asked.
#pragma once

#include "cnn/layers.hpp"
#include "cnn/model.hpp"

#include <memory>
#include <optional>
#include <variant>

namespace semap::cnn {

struct NetworkOptions {
  bool reuse_memory = true;  // false: every tensor keeps its own bytes (tests read them all)
  bool timed_layers = false;  // a GPU timestamp stage per layer ("cnn/<layer name>")
  // Convolution register blocking; default: choose_blocking per layer and device.
  std::optional<ConvBlocking> blocking{};
  // fp16 weights in every convolution that runs the uniform kernel with 8-channel blocks.
  bool half_weights = false;
  // 3×3 stride-1 convolutions by Winograd F(m×m, 3×3) with this m (2 or 4; 0: the direct
  // kernels everywhere); ignored where `blocking` is given. Accuracy: tests/cnn, RESULTS.md.
  std::uint32_t winograd_tile = 4;
  // Read activations (and the RGB8 input, the Winograd products) through uniform texel buffers
  // where the device's maxTexelBufferElements allows (every kernel keeps its storage-buffer
  // variant for larger ranges); false forces the storage-buffer kernels everywhere.
  bool texel_buffers = true;
};

class Network {
public:
  Network(gpu::Context& ctx, Model model, NetworkOptions options = {});
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  const Model& model() const { return model_; }
  std::size_t arena_bytes() const { return arena_.bytes(); }
  std::size_t scratch_bytes() const { return scratch_.bytes(); }
  // Sum of every tensor's bytes: what the arena would need without reuse.
  std::size_t unplanned_bytes() const { return unplanned_bytes_; }
  // Layers whose kernels read their input through texel buffers (NetworkOptions::texel_buffers).
  std::size_t texel_layers() const { return texel_layers_; }

  TensorView tensor(int id);
  TensorView input() { return tensor(model_.input); }
  TensorView output() { return tensor(model_.output); }
  gpu::TypedBuffer<std::uint32_t>& labels() { return labels_; }  // argmax of the output per cell
  gpu::Buffer& rgb8() { return rgb8_; }  // 8-bit RGB input for record_from_rgb8

  // Records the forward pass from input() to output() and labels().
  void record(gpu::CommandStream& s);
  // Records the normalisation of rgb8() into input() first (the network's input convention).
  void record_from_rgb8(gpu::CommandStream& s);

  // Convenience for tools and tests: upload, run with one submission, download.
  std::vector<float> run(std::span<const float> input_nchw);
  std::vector<float> download(int tensor);

  // Debug check: runs the pass, then the CPU reference (network_cpu of this network's model, or
  // of `reference`, which must have the same layers and shapes), and names the first layer (in
  // execution order) and element whose output differs by more than abs_tol and
  // rel_tol·|reference|. Needs reuse_memory = false (every tensor must still be readable).
  struct Difference {
    std::string layer;
    const char* op = "";
    std::size_t channel = 0, y = 0, x = 0;
    float gpu = 0, cpu = 0;
  };
  std::optional<Difference> first_difference(std::span<const float> input_nchw, float abs_tol = 1e-4f,
                                             float rel_tol = 1e-3f, const Model* reference = nullptr);

private:
  using Driver = std::variant<Conv2d, WinogradConv, ConvTranspose, MaxPool, Eltwise, Softmax>;
  void plan();

  gpu::Context& ctx_;
  Model model_;
  NetworkOptions options_;
  std::size_t texel_layers_ = 0;
  std::vector<std::size_t> offsets_;
  std::size_t unplanned_bytes_ = 0;
  gpu::Buffer arena_;
  gpu::Buffer scratch_;  // the Winograd layers' transformed tiles and products, one layer at a time
  std::vector<std::unique_ptr<Driver>> drivers_;
  Preprocess preprocess_;
  Argmax argmax_;
  gpu::Buffer rgb8_;
  gpu::TypedBuffer<std::uint32_t> labels_;
};

// CPU reference of the whole forward pass: every tensor of the model, indexed by tensor id.
std::vector<std::vector<float>> network_cpu(const Model& model, std::span<const float> input_nchw);

}  // namespace semap::cnn

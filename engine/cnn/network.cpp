#include "cnn/network.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace semap::cnn {
namespace {

std::size_t align_up(std::size_t v, std::size_t a) { return (v + a - 1) / a * a; }

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

Network::Network(gpu::Context& ctx, Model model, NetworkOptions options)
    : ctx_(ctx),
      model_(std::move(model)),
      options_(options),
      preprocess_(ctx, model_.input_shape().w, model_.input_shape().h, options_.texel_buffers),
      argmax_(ctx, model_.output_shape()),
      rgb8_(ctx, align_up(std::size_t{model_.input_shape().w} * model_.input_shape().h * 3, 4), "cnn rgb8"),
      labels_(ctx, std::size_t{model_.output_shape().w} * model_.output_shape().h, "cnn labels") {
  plan();
  std::size_t scratch = 16;
  for (const auto& l : model_.layers) {
    const auto& in = model_.shape(l.inputs.at(0));
    const auto& out = model_.shape(l.output);
    switch (l.op) {
      case LayerOp::conv: {
        ConvBlocking b = options_.blocking.value_or(choose_blocking(ctx, l, in, out, options_.winograd_tile));
        b.texels = b.texels && options_.texel_buffers;
        if (b.kernel == ConvKernel::winograd) {
          WinogradBlocking wb{b.tile, b.pixels};
          wb.texels = b.texels;
          auto& w = std::get<WinogradConv>(
              *drivers_.emplace_back(std::make_unique<Driver>(std::in_place_type<WinogradConv>, ctx, l, in, out, wb)));
          scratch = std::max(scratch, w.scratch_bytes());
          texel_layers_ += w.input_texels() ? 1 : 0;
          break;
        }
        if (options_.half_weights && b.kernel == ConvKernel::uniform && b.channels == 8) b.half_weights = true;
        texel_layers_ += std::get<Conv2d>(*drivers_.emplace_back(
                                              std::make_unique<Driver>(std::in_place_type<Conv2d>, ctx, l, in, out, b)))
                             .texels();
        break;
      }
      case LayerOp::conv_transpose:
        texel_layers_ += std::get<ConvTranspose>(*drivers_.emplace_back(std::make_unique<Driver>(
                                                     std::in_place_type<ConvTranspose>, ctx, l, in, out,
                                                     options_.texel_buffers)))
                             .texels();
        break;
      case LayerOp::max_pool:
        texel_layers_ += std::get<MaxPool>(*drivers_.emplace_back(std::make_unique<Driver>(
                                               std::in_place_type<MaxPool>, ctx, l, in, out, options_.texel_buffers)))
                             .texels();
        break;
      case LayerOp::add:
      case LayerOp::relu:
        texel_layers_ += std::get<Eltwise>(*drivers_.emplace_back(std::make_unique<Driver>(
                                               std::in_place_type<Eltwise>, ctx, out.count(), l.op == LayerOp::add,
                                               l.relu, options_.texel_buffers)))
                             .texels();
        break;
      case LayerOp::softmax:
        drivers_.push_back(std::make_unique<Driver>(std::in_place_type<Softmax>, ctx, out));
        break;
    }
  }
  scratch_ = gpu::Buffer(ctx, scratch, "cnn winograd scratch");
}

// Lifetime-based placement: tensor t lives from the layer that writes it to the last layer
// that reads it (the input from before the first layer, the output to the end). Tensors are
// placed largest first at the lowest offset not overlapping, in address, any already placed
// tensor whose lifetime overlaps.
void Network::plan() {
  const std::size_t n = model_.tensors.size();
  const int layers = static_cast<int>(model_.layers.size());
  std::vector<int> first(n, layers), last(n, -1);
  first[static_cast<std::size_t>(model_.input)] = -1;
  for (int i = 0; i < layers; ++i) {
    const auto& l = model_.layers[static_cast<std::size_t>(i)];
    first[static_cast<std::size_t>(l.output)] = std::min(first[static_cast<std::size_t>(l.output)], i);
    for (int t : l.inputs) last[static_cast<std::size_t>(t)] = std::max(last[static_cast<std::size_t>(t)], i);
  }
  last[static_cast<std::size_t>(model_.output)] = layers;
  for (std::size_t t = 0; t < n; ++t) last[t] = std::max(last[t], first[t]);  // written, never read
  const std::size_t align = std::max<std::size_t>(
      {ctx_.limits().minStorageBufferOffsetAlignment, ctx_.limits().minTexelBufferOffsetAlignment, 64});
  std::vector<std::size_t> bytes(n);
  for (std::size_t t = 0; t < n; ++t) {
    bytes[t] = align_up(model_.tensors[t].count() * 4, align);
    unplanned_bytes_ += bytes[t];
  }
  offsets_.assign(n, 0);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return bytes[a] > bytes[b]; });
  std::vector<std::size_t> placed;
  std::size_t total = 0;
  for (std::size_t t : order) {
    std::size_t offset = 0;
    if (options_.reuse_memory) {
      std::vector<std::pair<std::size_t, std::size_t>> busy;
      for (std::size_t p : placed)
        if (first[p] <= last[t] && first[t] <= last[p]) busy.emplace_back(offsets_[p], offsets_[p] + bytes[p]);
      std::sort(busy.begin(), busy.end());
      for (const auto& [lo, hi] : busy) {
        if (offset + bytes[t] <= lo) break;
        offset = std::max(offset, hi);
      }
    } else {
      offset = total;
    }
    offsets_[t] = offset;
    total = std::max(total, offset + bytes[t]);
    placed.push_back(t);
  }
  if (total > ctx_.limits().maxStorageBufferRange)
    throw std::invalid_argument("cnn: activations need " + std::to_string(total) +
                                " bytes, over the device's maxStorageBufferRange");
  arena_ = gpu::Buffer(ctx_, std::max<std::size_t>(total, 16), "cnn activations");
}

TensorView Network::tensor(int id) {
  const auto t = static_cast<std::size_t>(id);
  return {&arena_, offsets_.at(t), model_.tensors.at(t).count() * 4};
}

void Network::record(gpu::CommandStream& s) {
  for (std::size_t i = 0; i < model_.layers.size(); ++i) {
    const auto& l = model_.layers[i];
    if (options_.timed_layers) s.begin_stage("cnn/" + l.name);
    const TensorView in = tensor(l.inputs[0]);
    const TensorView out = tensor(l.output);
    std::visit(Overloaded{
                   [&](const Conv2d& k) { k.record(s, in, out, l.inputs.size() > 1 ? tensor(l.inputs[1]) : TensorView{}); },
                   [&](const WinogradConv& k) {
                     k.record(s, in, out, l.inputs.size() > 1 ? tensor(l.inputs[1]) : TensorView{}, whole(scratch_));
                   },
                   [&](const ConvTranspose& k) { k.record(s, in, out); },
                   [&](const MaxPool& k) { k.record(s, in, out); },
                   [&](const Eltwise& k) { k.record(s, in, l.inputs.size() > 1 ? tensor(l.inputs[1]) : in, out); },
                   [&](const Softmax& k) { k.record(s, in, out); },
               },
               *drivers_[i]);
    if (options_.timed_layers) s.end_stage();
  }
  if (options_.timed_layers) s.begin_stage("cnn/argmax");
  argmax_.record(s, output(), whole(labels_.raw()));
  if (options_.timed_layers) s.end_stage();
}

void Network::record_from_rgb8(gpu::CommandStream& s) {
  if (options_.timed_layers) s.begin_stage("cnn/preprocess");
  preprocess_.record(s, whole(rgb8_), input());
  if (options_.timed_layers) s.end_stage();
  record(s);
}

std::vector<float> Network::run(std::span<const float> input_nchw) {
  if (input_nchw.size() != model_.input_shape().count())
    throw std::invalid_argument("cnn: input has " + std::to_string(input_nchw.size()) + " values, the model takes " +
                                std::to_string(model_.input_shape().count()));
  const TensorView in = input();
  arena_.write(std::as_bytes(input_nchw), in.offset);
  gpu::CommandStream s(ctx_, 0, static_cast<std::uint32_t>(model_.layers.size() + 4));
  s.begin();
  record(s);
  s.submit();
  s.wait();
  return download(model_.output);
}

std::vector<float> Network::download(int id) {
  const TensorView v = tensor(id);
  std::vector<float> values(v.bytes / 4);
  arena_.read(std::as_writable_bytes(std::span(values)), v.offset);
  return values;
}

std::optional<Network::Difference> Network::first_difference(std::span<const float> input_nchw, float abs_tol,
                                                             float rel_tol, const Model* reference) {
  if (options_.reuse_memory)
    throw std::logic_error("cnn: first_difference needs a network built with reuse_memory = false");
  const Model& ref = reference ? *reference : model_;
  if (ref.tensors != model_.tensors || ref.layers.size() != model_.layers.size())
    throw std::invalid_argument("cnn: the reference model differs in layers or shapes");
  run(input_nchw);
  const auto expected = network_cpu(ref, input_nchw);
  for (const auto& l : model_.layers) {
    const auto gpu = download(l.output);
    const auto& cpu = expected[static_cast<std::size_t>(l.output)];
    const auto& shape = model_.shape(l.output);
    for (std::size_t i = 0; i < gpu.size(); ++i) {
      const float d = std::abs(gpu[i] - cpu[i]);
      if (d <= abs_tol || d <= rel_tol * std::abs(cpu[i])) continue;
      const std::size_t plane = std::size_t{shape.h} * shape.w;
      return Difference{l.name, op_name(l.op), i / plane, i % plane / shape.w, i % shape.w, gpu[i], cpu[i]};
    }
  }
  return std::nullopt;
}

std::vector<std::vector<float>> network_cpu(const Model& model, std::span<const float> input_nchw) {
  std::vector<std::vector<float>> t(model.tensors.size());
  t[static_cast<std::size_t>(model.input)].assign(input_nchw.begin(), input_nchw.end());
  for (const auto& l : model.layers) {
    const auto& x = t[static_cast<std::size_t>(l.inputs[0])];
    const auto& in = model.shape(l.inputs[0]);
    const auto& out = model.shape(l.output);
    std::span<const float> second;
    if (l.inputs.size() > 1) second = t[static_cast<std::size_t>(l.inputs[1])];
    auto& y = t[static_cast<std::size_t>(l.output)];
    switch (l.op) {
      case LayerOp::conv: y = conv2d_cpu(x, in, l, out, second); break;
      case LayerOp::conv_transpose: y = conv_transpose_cpu(x, in, l, out); break;
      case LayerOp::max_pool: y = max_pool_cpu(x, in, l, out); break;
      case LayerOp::add: y = eltwise_cpu(x, second, true, l.relu); break;
      case LayerOp::relu: y = eltwise_cpu(x, {}, false, true); break;
      case LayerOp::softmax: y = softmax_cpu(x, out); break;
    }
  }
  return t;
}

}  // namespace semap::cnn

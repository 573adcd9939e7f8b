#include "cnn/max_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <limits>

namespace semap::cnn {
namespace {
constexpr std::uint32_t kPixels = 4;  // outputs per invocation (PX in cnn/max_pool.comp)

gpu::SpecConstants pool_constants(const Layer& l, TensorShape in, bool texels) {
  const bool vec4_rows = in.w % 4 == 0 && (kPixels * l.stride) % 4 == 0 && l.pad <= 4;
  const auto set = [&](const auto& k) {
    return gpu::SpecConstants()
        .set(k.K, l.kernel)
        .set(k.STRIDE, l.stride)
        .set(k.PAD, l.pad)
        .set(k.VEC4_ROWS, vec4_rows ? 1u : 0u);
  };
  return texels ? set(kernels::cnn_max_pool_texels) : set(kernels::cnn_max_pool);
}
}  // namespace

MaxPool::MaxPool(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, bool texels)
    : texels_(texels && texels_fit(ctx, in.count() * 4)),
      params_{in.c, in.h, in.w, layer.pad, out.h, out.w, layer.kernel, layer.stride},
      kernel_(ctx, texels_ ? gpu::KernelId(kernels::cnn_max_pool_texels) : gpu::KernelId(kernels::cnn_max_pool),
              gpu::image_workgroup(ctx), pool_constants(layer, in, texels_)) {
  if (layer.kernel == 0 || layer.stride == 0 || layer.kernel > 8 || layer.stride > 8)
    throw std::invalid_argument("cnn/max_pool: layer '" + layer.name + "' has kernel " + std::to_string(layer.kernel) +
                                " and stride " + std::to_string(layer.stride) + " (1..8 each supported)");
}

void MaxPool::record(gpu::CommandStream& s, TensorView in, TensorView out) const {
  check_view(in, std::size_t{params_.c} * params_.in_h * params_.in_w, "max_pool input");
  check_view(out, std::size_t{params_.c} * params_.out_h * params_.out_w, "max_pool output");
  // Per output: its K×K window once (windows of neighbours overlap; the kernel loads rows once).
  const double outputs = double(params_.c) * params_.out_h * params_.out_w;
  s.annotate({.read_bytes = double(params_.c) * params_.in_h * params_.in_w * 4,
              .written_bytes = outputs * 4,
              .flops = outputs * params_.kernel * params_.kernel,
              .flops_known = true});
  s.dispatch(kernel_, {read_floats(in, texels_), out.write(), read_vec4s(in, texels_)}, params_,
             kernel_.groups_for((params_.out_w + kPixels - 1) / kPixels, params_.out_h, params_.c));
}

std::vector<float> max_pool_cpu(std::span<const float> in, TensorShape is, const Layer& l, TensorShape os) {
  std::vector<float> out(os.count());
  for (std::uint32_t c = 0; c < os.c; ++c)
    for (std::uint32_t y = 0; y < os.h; ++y)
      for (std::uint32_t x = 0; x < os.w; ++x) {
        float m = -std::numeric_limits<float>::infinity();
        for (std::uint32_t dy = 0; dy < l.kernel; ++dy)
          for (std::uint32_t dx = 0; dx < l.kernel; ++dx) {
            const int iy = int(y * l.stride + dy) - int(l.pad), ix = int(x * l.stride + dx) - int(l.pad);
            if (iy >= 0 && iy < int(is.h) && ix >= 0 && ix < int(is.w))
              m = std::max(m, in[(std::size_t{c} * is.h + iy) * is.w + ix]);
          }
        out[(std::size_t{c} * os.h + y) * os.w + x] = m;
      }
  return out;
}

}  // namespace semap::cnn

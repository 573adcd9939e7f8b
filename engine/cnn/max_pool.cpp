#include "cnn/max_pool.hpp"

#include <algorithm>
#include <limits>

namespace semap::cnn {

MaxPool::MaxPool(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out)
    : params_{in.c, in.h, in.w, layer.pad, out.h, out.w, layer.kernel, layer.stride},
      kernel_(ctx, kernels::cnn_max_pool, gpu::image_workgroup(ctx)) {}

void MaxPool::record(gpu::CommandStream& s, TensorView in, TensorView out) const {
  check_view(in, std::size_t{params_.c} * params_.in_h * params_.in_w, "max_pool input");
  check_view(out, std::size_t{params_.c} * params_.out_h * params_.out_w, "max_pool output");
  s.dispatch(kernel_, {in.read(), out.write()}, params_, kernel_.groups_for(params_.out_w, params_.out_h, params_.c));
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

// Sums of fixed-length float vectors on the device (kernel gpu/reduce): rows[M][K] -> K sums,
// in two dispatches (per-workgroup partials, then one workgroup over the partials), both
// recorded into the caller's stream so no host round trip separates them.
#pragma once

#include "gpu/buffer.hpp"
#include "gpu/command_stream.hpp"
#include "gpu/kernel.hpp"

#include <span>
#include <vector>

namespace semap::gpu {

struct ReducePush {
  std::uint32_t row_count;
  std::uint32_t row_stride;
  std::uint32_t first_row;
  std::uint32_t pad0;
};

class Reduce {
public:
  // k: vector length (1..64, at most the workgroup size); max_groups bounds the partials.
  Reduce(Context& ctx, std::uint32_t k, std::uint32_t workgroup = 64, std::uint32_t max_groups = 256);

  std::uint32_t k() const { return k_; }
  // Records sums of rows [first_row, first_row + rows) of `input` (row_stride floats apart)
  // into out[out_offset_floats .. + K).
  void record(CommandStream& stream, const Buffer& input, std::uint32_t rows, Buffer& out,
              std::uint32_t row_stride = 0, std::uint32_t first_row = 0, std::size_t out_offset_floats = 0);
  // Second pass only: for kernels that already wrote per-workgroup partials (e.g. ICP).
  void record_final(CommandStream& stream, const Buffer& partials, std::uint32_t partial_rows, Buffer& out,
                    std::size_t out_offset_floats = 0);

private:
  Context& ctx_;
  std::uint32_t k_;
  std::uint32_t max_groups_;
  TypedKernel<ReducePush> kernel_;  // both passes: the second is the first over the partials
  Buffer partials_;
};

// CPU reference: the same sums in double precision.
std::vector<double> reduce_cpu(std::span<const float> rows, std::uint32_t k, std::uint32_t row_count,
                               std::uint32_t row_stride = 0);

}  // namespace semap::gpu

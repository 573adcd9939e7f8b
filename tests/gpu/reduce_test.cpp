#include "gpu/reduce.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

#include <cmath>

namespace semap::gpu {
namespace {

using test::GpuTest;

struct ReduceCase {
  std::uint32_t k, rows, stride, workgroup;
};

class ReduceTest : public GpuTest, public ::testing::WithParamInterface<ReduceCase> {};

TEST_P(ReduceTest, MatchesTheDoublePrecisionSums) {
  const auto c = GetParam();
  const std::uint32_t stride = c.stride ? c.stride : c.k;
  const auto rows = test::random_floats(std::size_t{c.rows} * stride, -1.0f, 1.0f, 1234 + c.rows);
  TypedBuffer<float> input(ctx(), rows.size(), "rows");
  TypedBuffer<float> out(ctx(), c.k, "sums");
  input.upload(rows);
  out.poison();  // NaN everywhere: an unwritten sum fails the comparison
  Reduce reduce(ctx(), c.k, c.workgroup);
  CommandStream s(ctx());
  s.begin();
  reduce.record(s, input, c.rows, out, stride);
  s.submit();
  s.wait();
  const auto gpu = out.download();
  const auto cpu = reduce_cpu(rows, c.k, c.rows, stride);
  for (std::uint32_t j = 0; j < c.k; ++j) {
    double abs_sum = 0;
    for (std::uint32_t r = 0; r < c.rows; ++r) abs_sum += std::fabs(rows[std::size_t{r} * stride + j]);
    // Float accumulation: error grows at most like eps · Σ|x| (tree) plus the serial part.
    EXPECT_NEAR(gpu[j], cpu[j], 1e-5 * abs_sum + 1e-6) << "component " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(OddSizes, ReduceTest,
                         ::testing::Values(ReduceCase{1, 1, 0, 64}, ReduceCase{3, 7, 0, 64},
                                           ReduceCase{27, 1001, 0, 64}, ReduceCase{29, 76799, 32, 64},
                                           ReduceCase{5, 123457, 0, 128}, ReduceCase{8, 333, 0, 8}, ReduceCase{29, 1000, 29, 48}, ReduceCase{64, 99, 64, 64}));

TEST_F(GpuTest, ReduceRejectsBadShapes) {
  EXPECT_THROW(Reduce(ctx(), 0), std::invalid_argument);
  EXPECT_THROW(Reduce(ctx(), 65), std::invalid_argument);
  EXPECT_THROW(Reduce(ctx(), 29, 16), std::invalid_argument);
  Reduce r(ctx(), 4);
  TypedBuffer<float> input(ctx(), 40, "rows"), out(ctx(), 4, "sums");
  CommandStream s(ctx());
  s.begin();
  EXPECT_THROW(r.record(s, input, 11, out), std::out_of_range);
  EXPECT_THROW(r.record(s, input, 10, out, 3), std::invalid_argument);
  r.record(s, input, 10, out);
  s.submit();
  s.wait();
}

}  // namespace
}  // namespace semap::gpu

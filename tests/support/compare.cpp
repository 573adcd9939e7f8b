#include "support/compare.hpp"

#include <cmath>

namespace semap::test {
namespace {

bool close(float a, float b, float abs_tol, float rel_tol) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  const float diff = std::fabs(a - b);
  return diff <= abs_tol || diff <= rel_tol * std::fabs(b);
}

}  // namespace

::testing::AssertionResult all_close(std::span<const float> actual, std::span<const float> expected, float abs_tol,
                                     float rel_tol) {
  if (actual.size() != expected.size())
    return ::testing::AssertionFailure() << "sizes " << actual.size() << " vs " << expected.size();
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < actual.size(); ++i)
    if (!close(actual[i], expected[i], abs_tol, rel_tol) && bad++ == 0) first = i;
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << bad << " of " << actual.size() << " elements differ (abs " << abs_tol
                                       << ", rel " << rel_tol << "), first at " << first << ": " << actual[first]
                                       << " vs expected " << expected[first];
}

::testing::AssertionResult all_close(std::span<const glm::vec4> actual, std::span<const glm::vec4> expected,
                                     float abs_tol, float rel_tol) {
  return all_close(std::span<const float>(&actual.data()->x, actual.size() * 4),
                   std::span<const float>(&expected.data()->x, expected.size() * 4), abs_tol, rel_tol);
}

::testing::AssertionResult nmse_below(std::span<const double> actual, std::span<const double> expected, double tol) {
  if (actual.size() != expected.size())
    return ::testing::AssertionFailure() << "sizes " << actual.size() << " vs " << expected.size();
  double err = 0, ref = 0;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    err += (actual[i] - expected[i]) * (actual[i] - expected[i]);
    ref += expected[i] * expected[i];
  }
  const double nmse = ref > 0 ? err / ref : err;
  if (nmse <= tol && std::isfinite(nmse)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "NMSE " << nmse << " above " << tol;
}

std::vector<float> random_floats(std::size_t n, float lo, float hi, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<float> v(n);
  for (auto& x : v) x = dist(rng);
  return v;
}

std::vector<float> random_distributions(std::uint32_t classes, std::size_t cells, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, 2.0f);
  std::vector<float> p(cells * classes);
  for (std::size_t v = 0; v < cells; ++v) {
    float z = 0;
    for (std::uint32_t c = 0; c < classes; ++c) z += p[c * cells + v] = std::exp(n(rng));
    for (std::uint32_t c = 0; c < classes; ++c) p[c * cells + v] /= z;
  }
  return p;
}

}  // namespace semap::test

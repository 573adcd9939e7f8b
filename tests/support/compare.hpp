// One comparison helper per kind of result, with the tolerance stated at the call:
// element-wise absolute-or-relative for images, NMSE for reductions, exact for labels.
#pragma once

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace semap::test {

// Passes when |a - b| <= abs_tol or <= rel_tol·|b| for every element; NaN equals NaN only if
// both are NaN. On failure names the first differing index and counts the rest.
::testing::AssertionResult all_close(std::span<const float> actual, std::span<const float> expected,
                                     float abs_tol, float rel_tol = 0.0f);
::testing::AssertionResult all_close(std::span<const glm::vec4> actual, std::span<const glm::vec4> expected,
                                     float abs_tol, float rel_tol = 0.0f);
// Normalised mean squared error sum((a-b)^2) / sum(b^2) <= tol.
::testing::AssertionResult nmse_below(std::span<const double> actual, std::span<const double> expected, double tol);
template <typename T>
::testing::AssertionResult all_equal(std::span<const T> actual, std::span<const T> expected) {
  if (actual.size() != expected.size())
    return ::testing::AssertionFailure() << "sizes " << actual.size() << " vs " << expected.size();
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < actual.size(); ++i)
    if (!(actual[i] == expected[i]) && bad++ == 0) first = i;
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << bad << " of " << actual.size() << " differ, first at " << first << ": "
                                       << +actual[first] << " vs " << +expected[first];
}

// Deterministic random data.
std::vector<float> random_floats(std::size_t n, float lo, float hi, std::uint32_t seed);
// `cells` random probability distributions over `classes`, channel-major (classes × cells),
// as the CNN's softmax output S̃ is laid out.
std::vector<float> random_distributions(std::uint32_t classes, std::size_t cells, std::uint32_t seed);

}  // namespace semap::test

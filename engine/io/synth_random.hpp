// Deterministic randomness for synthetic scenes: our own generator and distributions, so the same
// seed gives the same room on every standard library, and per-pixel noise from a counter-based
// hash, so results do not depend on how frames or rows are split between threads.
#pragma once

#include <cmath>
#include <cstdint>

namespace semap::io::synth {

constexpr std::uint64_t mix64(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

constexpr std::uint64_t hash(std::uint64_t a, std::uint64_t b) { return mix64(a ^ mix64(b)); }
constexpr std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c) { return hash(hash(a, b), c); }

// Uniform in [0, 1) from the top 24 bits.
constexpr float unit(std::uint64_t h) { return float(h >> 40) * (1.0f / 16777216.0f); }

class Rng {
public:
  explicit Rng(std::uint64_t seed) : state_(mix64(seed)) {}
  std::uint64_t next() { return mix64(state_++); }
  float uniform() { return unit(next()); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) { return lo + int(next() % std::uint64_t(hi - lo + 1)); }  // inclusive
  bool chance(float p) { return uniform() < p; }
  float normal() {  // Box-Muller
    const float u1 = 1.0f - uniform(), u2 = uniform();
    return std::sqrt(-2.0f * std::log(u1)) * std::cos(6.2831853f * u2);
  }
  Rng fork(std::uint64_t salt) { return Rng(hash(next(), salt)); }

private:
  std::uint64_t state_;
};

}  // namespace semap::io::synth

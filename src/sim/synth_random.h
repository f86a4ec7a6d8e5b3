// Deterministic random numbers for the synthetic data: std::mt19937_64 seeded explicitly, with
// the uniform and normal conversions made here from the engine's raw 64-bit output (the
// std:: distributions are implementation-defined, so they would give different sequences and
// training sets on different standard libraries). Private to src/sim.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "core/splitmix64.h"

namespace hotrack::internal {

/// SplitMix64's finaliser: a bijective mix of 64 bits, used to derive independent seeds from
/// (seed, stream, index) tuples.
inline std::uint64_t mixBits(std::uint64_t x) { return splitMix64(x); }

/// A seed for item `index` of stream `stream` under the user's `seed`.
inline std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return mixBits(mixBits(mixBits(seed) ^ (stream * 0xD1B54A32D192ED03ull)) ^ index);
}

/// A small wrapper of std::mt19937_64 with portable conversions.
class SynthRng {
 public:
  explicit SynthRng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t bits() { return engine_(); }
  /// Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return double(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0 (from 53 bits: the bias is negligible for small n).
  int index(int n) {
    const int i = static_cast<int>(uniform() * n);
    return i < n ? i : n - 1;
  }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }
  /// Standard normal by the Box–Muller transform (one value per two draws; no caching, so the
  /// stream position depends only on the number of calls).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace hotrack::internal

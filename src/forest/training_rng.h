// training_rng.h — the random numbers of forest training: SplitMix64 with this file's own
// conversions, so that a seed gives the same forest with every compiler and standard library
// (std:: distributions are not specified bit for bit).
#pragma once

#include <cstdint>

#include "core/splitmix64.h"

namespace hotrack::internal {

/// A seed for the stream named by (seed, a, b): e.g. (seed, tree, node).
inline std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) {
  return mix64(mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ (a + 0x632BE59BD9B4E019ull)) ^
               (b + 0x85157AF5ull));
}

class TrainingRng {
 public:
  explicit TrainingRng(std::uint64_t seed) : bits_(seed) {}
  std::uint64_t next() { return bits_.next(); }
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in 0 … n−1 (n >= 1, below 2^32): the high word times n, bias below 2^-32·n.
  std::uint64_t below(std::uint64_t n) { return ((next() >> 32) * n) >> 32; }

 private:
  SplitMix64 bits_;
};

}  // namespace hotrack::internal

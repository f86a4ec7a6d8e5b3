// core/splitmix64.h — SplitMix64 (Steele, Lea & Flood 2014): a small, fast generator whose
// output is the same with every compiler and standard library, for the parts of the library
// that must be deterministic (forest training, the supporting plane's RANSAC).
#pragma once

#include <cstdint>

namespace hotrack::internal {

/// SplitMix64's output function: a good 64-bit mix of `z`.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// SplitMix64's finaliser: one step of the generator from state `x` (golden-ratio increment,
/// then the mix), a bijection used to derive independent seeds from (seed, index) tuples.
inline std::uint64_t splitMix64(std::uint64_t x) { return mix64(x + 0x9E3779B97F4A7C15ull); }

/// The generator: the state advances by the golden-ratio increment, the output is its mix.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return mix64(state_ += 0x9E3779B97F4A7C15ull); }

 private:
  std::uint64_t state_;
};

}  // namespace hotrack::internal

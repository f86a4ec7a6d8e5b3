// Random numbers that are the same with every standard library: std::mt19937_64's output is
// fixed by the standard, but std::uniform_real_distribution and std::normal_distribution are
// not (each library picks its algorithm), and neither is std::log's last bit. So the uniform and
// normal variates here are made from the raw engine output with IEEE-754 basic operations only
// (+ − × ÷ √, exact frexp), which every conforming machine rounds the same way. Private to
// src/sim.
#pragma once

#include <cstdint>
#include <random>

#include "core/splitmix64.h"

namespace hotrack::internal {

/// The natural logarithm of x > 0 from basic operations only (frexp, then the atanh series of
/// the mantissa), within a few ulp of std::log and the same on every machine. Precondition:
/// x is finite and > 0.
double portableLog(double x);

// splitMix64 (core/splitmix64.h) decorrelates seeds derived from one seed (seed, seed + 1, …).

class PortableRandom {
 public:
  explicit PortableRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1): the top 53 bits of one engine output.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Standard normal, Marsaglia's polar method (two variates per accepted pair).
  double normal();
  /// Approximately standard normal and four times cheaper: the sum of four 16-bit uniforms
  /// from one engine output, centred and scaled to unit variance (Irwin–Hall; its tails end at
  /// ±3.46). For the colour noise, where there are three values per pixel.
  double roughNormal() {
    const std::uint64_t r = engine_();
    const std::uint64_t sum =
        (r & 0xffff) + ((r >> 16) & 0xffff) + ((r >> 32) & 0xffff) + (r >> 48);
    // Each 16-bit value is uniform on {0, …, 65535}: mean 4 · 32767.5, variance 4 · (65536² −
    // 1)/12.
    return (static_cast<double>(sum) - 131070.0) * kRoughScale;
  }

 private:
  static constexpr double kRoughScale = 1.0 / 37837.227237206;  // 1 / √(4 · (65536² − 1) / 12)
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace hotrack::internal

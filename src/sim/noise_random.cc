#include "sim/noise_random.h"

#include <cmath>
#include <cstring>

namespace hotrack::internal {

double portableLog(double x) {
  // x = m · 2^e with m in [1, 2), read from the bits (exact; frexp is a library call).
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  int exponent = int((bits >> 52) & 0x7ff);
  int bias = 1023;
  if (exponent == 0) {  // subnormal: scale into the normal range first (exact)
    x *= 0x1.0p54;
    std::memcpy(&bits, &x, sizeof bits);
    exponent = int((bits >> 52) & 0x7ff);
    bias += 54;
  }
  bits = (bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull;
  double m;
  std::memcpy(&m, &bits, sizeof m);
  exponent -= bias;
  if (m > 1.41421356237309504880) {  // keep m in [√½, √2] so the series converges fast
    m *= 0.5;
    ++exponent;
  }
  // log m = 2·atanh(s), s = (m − 1)/(m + 1), |s| <= 0.172: 2·(s + s³/3 + s⁵/5 + …); the
  // terms after s^25 are below 1e-19.
  const double s = (m - 1) / (m + 1);
  const double s2 = s * s;
  // 1 / (2k + 1), k = 0 … 12, as constants: no division in the loop.
  static constexpr double kInverseOdd[13] = {1.0,      1.0 / 3,  1.0 / 5,  1.0 / 7,  1.0 / 9,
                                             1.0 / 11, 1.0 / 13, 1.0 / 15, 1.0 / 17, 1.0 / 19,
                                             1.0 / 21, 1.0 / 23, 1.0 / 25};
  double series = kInverseOdd[12];
  for (int k = 11; k >= 0; --k) series = kInverseOdd[k] + s2 * series;
  // ln 2 split so that exponent · ln2_hi is exact for |exponent| < 2^11.
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  return exponent * kLn2Hi + (exponent * kLn2Lo + 2 * s * series);
}

double PortableRandom::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2 * uniform() - 1;
    v = 2 * uniform() - 1;
    s = u * u + v * v;
  } while (s >= 1 || s == 0);
  const double factor = std::sqrt(-2 * portableLog(s) / s);  // √ is correctly rounded
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

}  // namespace hotrack::internal

// energy/pair_kernels.cc — the pair loops of E_a and E_s, compiled once per SIMD target by
// Highway (foreach_target re-includes this file) and dispatched at run time. Debian's default
// HWY_TARGETS already holds AVX3, AVX2, SSE4, SSSE3 and SCALAR for default x86-64 flags, so no
// target list is set here.
//
// Cost model: per (row, column-vector) pair the overlap kernel spends one hn::Exp (about 30
// instructions) and about 25 more, so it runs at about 2.6x expSum over as many lanes (AVX3 and
// AVX2 alike; benchmarks/pair_kernels_bench.cc). The division and square root of the closed form
// are replaced by one approximate reciprocal square root and a Newton step, because divide and
// sqrt throughput, not the FMA ports, would otherwise bound the loop; pairs too far apart to
// matter are cut before exp reaches subnormal floats (see OverlapStep). Two rows share every
// column load and the per-column factor w_j σj³ (about 10% faster than one row on AVX3; four
// rows gain under 2% there and lose on AVX2's 16 registers).
#include "energy/pair_kernels.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "energy/pair_kernels.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
// foreach_target must come before these.
#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "energy/simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace hotrack {
namespace internal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// (2π)^{3/2}: the constant of the Gaussian overlap.
constexpr double kTwoPiPow15 = 15.749609945722419;
// A PartLabel of no row: makes the wildcard comparison of a non-hand row never true.
constexpr std::uint32_t kNoLabel = 255;
constexpr std::uint8_t kHandWildcard = 9;  // kDataLabelHand (hotrack/data_mixture.h)
// Overlaps below exp(−70) ≈ 4e-31 of the pair's peak are dropped (see OverlapStep): far below
// float resolution of any sum that holds a nearer pair.
constexpr float kMaxExpArgument = 70.0f;

// One row against one vector of columns. With r = 1/sqrt(s):
//   O_ij = (2π)^{3/2} (σi σj r)³ exp(−d² r²/2);
// the row factor (2π)^{3/2} σi³ is applied once per row by the caller, so the lanes accumulate
// b_j r³ exp(..) with b_j = w_j σj³ (and that times r² (μj − μi) for the gradient).
template <bool kGrad, class D, class V>
HWY_INLINE void OverlapStep(D d, V xj, V yj, V zj, V sj, V bj, V xi, V yi, V zi, V si, V& acc,
                            V& gx, V& gy, V& gz) {
  const V dx = hn::Sub(xj, xi);
  const V dy = hn::Sub(yj, yi);
  const V dz = hn::Sub(zj, zi);
  const V d2 = hn::MulAdd(dz, dz, hn::MulAdd(dy, dy, hn::Mul(dx, dx)));
  const V r = ReciprocalSqrt(d, hn::Add(si, sj));
  const V inv_s = hn::Mul(r, r);
  const V arg = hn::Mul(d2, hn::Mul(inv_s, hn::Set(d, -0.5f)));
  // Pairs with d²/2s > kMaxExpArgument add exactly 0. The clamp keeps exp and the products
  // after it out of subnormal floats, which cost the processor a microcode assist each (3x
  // slower loops when a fifth of the pairs fall there).
  const V min_arg = hn::Set(d, -kMaxExpArgument);
  const V e = hn::Exp(d, hn::Max(arg, min_arg));
  const V o = hn::IfThenElseZero(hn::Gt(arg, min_arg), hn::Mul(e, hn::Mul(bj, hn::Mul(r, inv_s))));
  acc = hn::Add(acc, o);
  if (kGrad) {
    const V t = hn::Mul(o, inv_s);
    gx = hn::MulAdd(t, dx, gx);
    gy = hn::MulAdd(t, dy, gy);
    gz = hn::MulAdd(t, dz, gz);
  }
}

// Stores one row's sums, applying the row factor (2π)^{3/2} σi³.
template <bool kGrad, class D, class V>
HWY_INLINE void StoreOverlapRow(D d, float sigma2, V acc, V gx, V gy, V gz, double* value,
                                double* grad) {
  const double s = static_cast<double>(sigma2);
  const double factor = kTwoPiPow15 * s * std::sqrt(s);
  *value = factor * Sum(d, acc);
  if (kGrad) {
    grad[0] = factor * Sum(d, gx);
    grad[1] = factor * Sum(d, gy);
    grad[2] = factor * Sum(d, gz);
  }
}

// The column factors of a partial vector: sj and bj = w_j σj³. Lanes past `rest` get 0.
template <class D, class V>
HWY_INLINE void LoadOverlapColumnsTail(D d, const GaussianArrays& c, std::size_t j,
                                       std::size_t rest, V& xj, V& yj, V& zj, V& sj, V& bj) {
  xj = LoadPartial(d, c.x + j, rest);
  yj = LoadPartial(d, c.y + j, rest);
  zj = LoadPartial(d, c.z + j, rest);
  sj = LoadPartial(d, c.sigma2 + j, rest);
  const V wj = LoadPartial(d, c.weight + j, rest);
  bj = hn::Mul(wj, hn::Mul(sj, hn::Sqrt(sj)));
}

// The column factors of one whole vector.
template <class D, class V>
HWY_INLINE void LoadOverlapColumns(D d, const GaussianArrays& c, std::size_t j, V& xj, V& yj, V& zj,
                                   V& sj, V& bj) {
  xj = hn::LoadU(d, c.x + j);
  yj = hn::LoadU(d, c.y + j);
  zj = hn::LoadU(d, c.z + j);
  sj = hn::LoadU(d, c.sigma2 + j);
  const V wj = hn::LoadU(d, c.weight + j);
  bj = hn::Mul(wj, hn::Mul(sj, hn::Sqrt(sj)));
}

template <bool kGrad>
void OverlapRowsT(const GaussianArrays& rows, const GaussianArrays& cols, double* value,
                  double* grad) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const std::size_t n = hn::Lanes(d);
  const std::size_t padded = static_cast<std::size_t>(cols.padded > 0 ? cols.padded : 0);
  const std::size_t full = padded - padded % n;
  const int count = rows.count;
  int i = 0;
  // Two rows per column load.
  for (; i + 2 <= count; i += 2) {
    const V xa = hn::Set(d, rows.x[i]), ya = hn::Set(d, rows.y[i]), za = hn::Set(d, rows.z[i]);
    const V sa = hn::Set(d, rows.sigma2[i]);
    const V xb = hn::Set(d, rows.x[i + 1]), yb = hn::Set(d, rows.y[i + 1]);
    const V zb = hn::Set(d, rows.z[i + 1]), sb = hn::Set(d, rows.sigma2[i + 1]);
    V acc_a = hn::Zero(d), gxa = acc_a, gya = acc_a, gza = acc_a;
    V acc_b = acc_a, gxb = acc_a, gyb = acc_a, gzb = acc_a;
    V xj, yj, zj, sj, bj;
    for (std::size_t j = 0; j < full; j += n) {
      LoadOverlapColumns(d, cols, j, xj, yj, zj, sj, bj);
      OverlapStep<kGrad>(d, xj, yj, zj, sj, bj, xa, ya, za, sa, acc_a, gxa, gya, gza);
      OverlapStep<kGrad>(d, xj, yj, zj, sj, bj, xb, yb, zb, sb, acc_b, gxb, gyb, gzb);
    }
    if (full < padded) {
      LoadOverlapColumnsTail(d, cols, full, padded - full, xj, yj, zj, sj, bj);
      OverlapStep<kGrad>(d, xj, yj, zj, sj, bj, xa, ya, za, sa, acc_a, gxa, gya, gza);
      OverlapStep<kGrad>(d, xj, yj, zj, sj, bj, xb, yb, zb, sb, acc_b, gxb, gyb, gzb);
    }
    StoreOverlapRow<kGrad>(d, rows.sigma2[i], acc_a, gxa, gya, gza, value + i,
                           kGrad ? grad + 3 * i : nullptr);
    StoreOverlapRow<kGrad>(d, rows.sigma2[i + 1], acc_b, gxb, gyb, gzb, value + i + 1,
                           kGrad ? grad + 3 * (i + 1) : nullptr);
  }
  if (i < count) {
    const V xa = hn::Set(d, rows.x[i]), ya = hn::Set(d, rows.y[i]), za = hn::Set(d, rows.z[i]);
    const V sa = hn::Set(d, rows.sigma2[i]);
    V acc_a = hn::Zero(d), gxa = acc_a, gya = acc_a, gza = acc_a;
    V xj, yj, zj, sj, bj;
    for (std::size_t j = 0; j < full; j += n) {
      LoadOverlapColumns(d, cols, j, xj, yj, zj, sj, bj);
      OverlapStep<kGrad>(d, xj, yj, zj, sj, bj, xa, ya, za, sa, acc_a, gxa, gya, gza);
    }
    if (full < padded) {
      LoadOverlapColumnsTail(d, cols, full, padded - full, xj, yj, zj, sj, bj);
      OverlapStep<kGrad>(d, xj, yj, zj, sj, bj, xa, ya, za, sa, acc_a, gxa, gya, gza);
    }
    StoreOverlapRow<kGrad>(d, rows.sigma2[i], acc_a, gxa, gya, gza, value + i,
                           kGrad ? grad + 3 * i : nullptr);
  }
}

void OverlapRowsImpl(const GaussianArrays& rows, const GaussianArrays& cols, double* value,
                     double* grad) {
  if (grad != nullptr) {
    OverlapRowsT<true>(rows, cols, value, grad);
  } else {
    OverlapRowsT<false>(rows, cols, value, nullptr);
  }
}

// ---- semantic term ----

// The per-column vectors of the semantic kernel: position, label (as u32 lanes), p and p/r_max.
template <class D, class V, class VU>
HWY_INLINE void LoadSemanticColumns(D d, const GaussianArrays& c, std::size_t j, float inv_r_max,
                                    V& xj, V& yj, V& zj, VU& lj, V& pj, V& prj) {
  const hn::Rebind<std::uint8_t, D> du8;
  const hn::Rebind<std::uint32_t, D> du32;
  xj = hn::LoadU(d, c.x + j);
  yj = hn::LoadU(d, c.y + j);
  zj = hn::LoadU(d, c.z + j);
  lj = hn::PromoteTo(du32, hn::LoadU(du8, c.label + j));
  pj = hn::LoadU(d, c.probability + j);
  prj = hn::Mul(pj, hn::Set(d, inv_r_max));
}

// The same for a partial vector: lanes from `rest` on get p = 0.
template <class D, class V, class VU>
HWY_INLINE void LoadSemanticColumnsTail(D d, const GaussianArrays& c, std::size_t j,
                                        std::size_t rest, float inv_r_max, V& xj, V& yj, V& zj,
                                        VU& lj, V& pj, V& prj) {
  const hn::Rebind<std::uint8_t, D> du8;
  const hn::Rebind<std::uint32_t, D> du32;
  xj = LoadPartial(d, c.x + j, rest);
  yj = LoadPartial(d, c.y + j, rest);
  zj = LoadPartial(d, c.z + j, rest);
  lj = hn::PromoteTo(du32, LoadPartial(du8, c.label + j, rest));
  pj = LoadPartial(d, c.probability + j, rest);
  prj = hn::Mul(pj, hn::Set(d, inv_r_max));
}

// One row against one vector of columns (see the header for the formulas). `li` is the row's
// label, `alt` kHandWildcard for a hand-part row and kNoLabel otherwise.
template <bool kGrad, class D, class V, class VU>
HWY_INLINE void SemanticStep(D d, V xj, V yj, V zj, VU lj, V pj, V prj, V xi, V yi, V zi, VU li,
                             VU alt, V r_max, V& acc, V& gx, V& gy, V& gz) {
  const V dx = hn::Sub(xi, xj);
  const V dy = hn::Sub(yi, yj);
  const V dz = hn::Sub(zi, zj);
  const V d2 = hn::MulAdd(dz, dz, hn::MulAdd(dy, dy, hn::Mul(dx, dx)));
  const V dist = hn::Sqrt(d2);
  const auto match = hn::Or(hn::Eq(lj, li), hn::Eq(lj, alt));
  const auto active = hn::And(hn::RebindMask(d, match), hn::Le(dist, r_max));
  // α = (1 − d/r_max) p
  const V alpha = hn::IfThenElseZero(active, hn::NegMulAdd(prj, dist, pj));
  acc = hn::MulAdd(alpha, d2, acc);
  if (kGrad) {
    // p (2 − 3 d/r_max)
    const V g = hn::IfThenElseZero(
        active, hn::NegMulAdd(hn::Mul(prj, hn::Set(d, 3.0f)), dist, hn::Add(pj, pj)));
    gx = hn::MulAdd(g, dx, gx);
    gy = hn::MulAdd(g, dy, gy);
    gz = hn::MulAdd(g, dz, gz);
  }
}

template <bool kGrad, class D, class V>
HWY_INLINE void StoreSemanticRow(D d, V acc, V gx, V gy, V gz, double* value, double* grad) {
  *value = Sum(d, acc);
  if (kGrad) {
    grad[0] = Sum(d, gx);
    grad[1] = Sum(d, gy);
    grad[2] = Sum(d, gz);
  }
}

inline std::uint32_t WildcardFor(std::uint8_t row_label) {
  return row_label >= 2 && row_label <= 7 ? kHandWildcard : kNoLabel;
}

template <bool kGrad>
void SemanticRowsT(const GaussianArrays& rows, const std::uint8_t* row_labels,
                   const GaussianArrays& cols, float r_max, double* value, double* grad) {
  const hn::ScalableTag<float> d;
  const hn::Rebind<std::uint32_t, decltype(d)> du32;
  using V = hn::Vec<decltype(d)>;
  using VU = hn::Vec<decltype(du32)>;
  const std::size_t n = hn::Lanes(d);
  const std::size_t padded = static_cast<std::size_t>(cols.padded > 0 ? cols.padded : 0);
  const std::size_t full = padded - padded % n;
  const float inv_r_max = 1.0f / r_max;
  const V vr_max = hn::Set(d, r_max);
  const int count = rows.count;
  int i = 0;
  for (; i + 2 <= count; i += 2) {
    const V xa = hn::Set(d, rows.x[i]), ya = hn::Set(d, rows.y[i]), za = hn::Set(d, rows.z[i]);
    const V xb = hn::Set(d, rows.x[i + 1]), yb = hn::Set(d, rows.y[i + 1]);
    const V zb = hn::Set(d, rows.z[i + 1]);
    const VU la = hn::Set(du32, row_labels[i]), alt_a = hn::Set(du32, WildcardFor(row_labels[i]));
    const VU lb = hn::Set(du32, row_labels[i + 1]);
    const VU alt_b = hn::Set(du32, WildcardFor(row_labels[i + 1]));
    V acc_a = hn::Zero(d), gxa = acc_a, gya = acc_a, gza = acc_a;
    V acc_b = acc_a, gxb = acc_a, gyb = acc_a, gzb = acc_a;
    V xj, yj, zj, pj, prj;
    VU lj;
    for (std::size_t j = 0; j < full; j += n) {
      LoadSemanticColumns(d, cols, j, inv_r_max, xj, yj, zj, lj, pj, prj);
      SemanticStep<kGrad>(d, xj, yj, zj, lj, pj, prj, xa, ya, za, la, alt_a, vr_max, acc_a, gxa,
                          gya, gza);
      SemanticStep<kGrad>(d, xj, yj, zj, lj, pj, prj, xb, yb, zb, lb, alt_b, vr_max, acc_b, gxb,
                          gyb, gzb);
    }
    if (full < padded) {
      LoadSemanticColumnsTail(d, cols, full, padded - full, inv_r_max, xj, yj, zj, lj, pj, prj);
      SemanticStep<kGrad>(d, xj, yj, zj, lj, pj, prj, xa, ya, za, la, alt_a, vr_max, acc_a, gxa,
                          gya, gza);
      SemanticStep<kGrad>(d, xj, yj, zj, lj, pj, prj, xb, yb, zb, lb, alt_b, vr_max, acc_b, gxb,
                          gyb, gzb);
    }
    StoreSemanticRow<kGrad>(d, acc_a, gxa, gya, gza, value + i, kGrad ? grad + 3 * i : nullptr);
    StoreSemanticRow<kGrad>(d, acc_b, gxb, gyb, gzb, value + i + 1,
                            kGrad ? grad + 3 * (i + 1) : nullptr);
  }
  if (i < count) {
    const V xa = hn::Set(d, rows.x[i]), ya = hn::Set(d, rows.y[i]), za = hn::Set(d, rows.z[i]);
    const VU la = hn::Set(du32, row_labels[i]), alt_a = hn::Set(du32, WildcardFor(row_labels[i]));
    V acc_a = hn::Zero(d), gxa = acc_a, gya = acc_a, gza = acc_a;
    V xj, yj, zj, pj, prj;
    VU lj;
    for (std::size_t j = 0; j < full; j += n) {
      LoadSemanticColumns(d, cols, j, inv_r_max, xj, yj, zj, lj, pj, prj);
      SemanticStep<kGrad>(d, xj, yj, zj, lj, pj, prj, xa, ya, za, la, alt_a, vr_max, acc_a, gxa,
                          gya, gza);
    }
    if (full < padded) {
      LoadSemanticColumnsTail(d, cols, full, padded - full, inv_r_max, xj, yj, zj, lj, pj, prj);
      SemanticStep<kGrad>(d, xj, yj, zj, lj, pj, prj, xa, ya, za, la, alt_a, vr_max, acc_a, gxa,
                          gya, gza);
    }
    StoreSemanticRow<kGrad>(d, acc_a, gxa, gya, gza, value + i, kGrad ? grad + 3 * i : nullptr);
  }
}

void SemanticRowsImpl(const GaussianArrays& rows, const std::uint8_t* row_labels,
                      const GaussianArrays& cols, float r_max, double* value, double* grad) {
  if (grad != nullptr) {
    SemanticRowsT<true>(rows, row_labels, cols, r_max, value, grad);
  } else {
    SemanticRowsT<false>(rows, row_labels, cols, r_max, value, nullptr);
  }
}

// ---- the floor ----

double ExpSumImpl(const float* x, int count) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const std::size_t n = hn::Lanes(d);
  const std::size_t total = static_cast<std::size_t>(count > 0 ? count : 0);
  // Lanes are summed in float for blocks of 256 vectors and the blocks in double, so the
  // rounding error does not grow with n.
  const std::size_t block = 256 * n;
  double sum = 0.0;
  std::size_t i = 0;
  while (i + n <= total) {
    const std::size_t end = total - i > block ? i + block : total;
    V acc = hn::Zero(d);
    for (; i + n <= end; i += n) acc = hn::Add(acc, hn::Exp(d, hn::LoadU(d, x + i)));
    sum += Sum(d, acc);
  }
  if (i < total) {
    const auto m = hn::FirstN(d, total - i);
    sum += Sum(d, hn::IfThenElseZero(m, hn::Exp(d, LoadPartial(d, x + i, total - i))));
  }
  return sum;
}

std::int64_t TargetImpl() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace internal
}  // namespace hotrack
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hotrack {
namespace internal {

HWY_EXPORT(OverlapRowsImpl);
HWY_EXPORT(SemanticRowsImpl);
HWY_EXPORT(ExpSumImpl);
HWY_EXPORT(TargetImpl);

namespace {
// The target forceKernelTarget set (0: none), so availableKernelTargets can list every target
// even while one is forced (Highway's SupportedTargets then reports only the forced one).
std::int64_t g_forced_target = 0;
}  // namespace

void overlapRows(const GaussianArrays& rows, const GaussianArrays& cols, double* value,
                 double* grad) {
  HWY_DYNAMIC_DISPATCH(OverlapRowsImpl)(rows, cols, value, grad);
}

void semanticRows(const GaussianArrays& rows, const std::uint8_t* row_labels,
                  const GaussianArrays& cols, float r_max, double* value, double* grad) {
  HWY_DYNAMIC_DISPATCH(SemanticRowsImpl)(rows, row_labels, cols, r_max, value, grad);
}

double expSum(const float* x, int n) { return HWY_DYNAMIC_DISPATCH(ExpSumImpl)(x, n); }

const char* activeKernelTarget() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(TargetImpl)()); }

std::vector<std::int64_t> availableKernelTargets() {
  if (g_forced_target != 0) hwy::SetSupportedTargetsForTest(0);
  std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
  if (g_forced_target != 0) hwy::SetSupportedTargetsForTest(g_forced_target);
  return targets;
}

void forceKernelTarget(std::int64_t target) {
  // Highway would dispatch to a forced target even if the processor lacks it; only listed
  // targets are accepted, anything else restores the best one.
  if (target != 0) {
    bool listed = false;
    for (const std::int64_t t : availableKernelTargets()) listed = listed || t == target;
    if (!listed) target = 0;
  }
  g_forced_target = target;
  hwy::SetSupportedTargetsForTest(target);
}

const char* kernelTargetName(std::int64_t target) { return hwy::TargetName(target); }

}  // namespace internal
}  // namespace hotrack
#endif  // HWY_ONCE

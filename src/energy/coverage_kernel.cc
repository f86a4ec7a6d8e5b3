// energy/coverage_kernel.cc — E_d's loop (coverage_kernel.h), compiled once per SIMD target by
// Highway (foreach_target re-includes this file) and dispatched at run time, as pair_kernels.cc.
//
// Layout: float lanes over data Gaussians, a loop over the 30 model Gaussians (broadcast). The
// soft minimum needs the smallest gap before its exps (exp(−(g − m)/τ) stays in range only
// relative to m), so the work is done in passes over stack arrays of one vector of data:
//  1. screen, over all data: squared distances until every lane is inside some Gaussian's σ
//     (checked every kScreenCheck Gaussians). Data inside cost nothing (a rendered test frame's
//     at the true pose: 28–35 %); the rest are compacted (CompressStore) into scratch arrays,
//     so that the passes below, which hold the exps, run on full vectors of data that need them.
//  2. gaps g_i = r_i − σ_i for every i (r_i from an approximate reciprocal square root and a
//     Newton step: sqrt and divide throughput would otherwise bound the loop) and their minimum;
//  3. shares exp(−(g_i − m)/τ) and their sum, then s = m − τ log Σ and ρ(s);
//  4. with the gradient, k_i = ρ'(s) · share_i / (Σ_shares · r_i) times (d − μ_i) added to
//     per-lane accumulators, one triple per model Gaussian.
// Sums over data are kept in float lanes for kBlockVectors vectors, then added in double.
#include "energy/coverage_kernel.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#ifndef HOTRACK_ENERGY_COVERAGE_KERNEL_TYPES_
#define HOTRACK_ENERGY_COVERAGE_KERNEL_TYPES_
namespace hotrack::internal {

// The model as every target reads it, prepared once per call by coverageSums: means relative to
// `origin`, a float point near the hand. The data are moved by the same float origin in the
// kernel (exactly, or to half an ulp of the result, which is under 300 mm), so the differences
// d − μ lose only the rounding of μ − origin (~4e-6 mm) rather than of μ itself (~3e-5 mm at
// 500 mm from the camera).
struct CoverageModel {
  float x[kHandNumGaussians], y[kHandNumGaussians], z[kHandNumGaussians];
  float sigma[kHandNumGaussians], sigma2[kHandNumGaussians];
  float origin[3];
  float tau, inv_tau, c2;
};

// Lanes of the widest vector any target may have (Highway's HWY_MAX_BYTES is per target, and
// the dispatching code below sizes the scratch for all of them): 256 bytes of floats.
constexpr std::size_t kScratchLanes = 64;

}  // namespace hotrack::internal
#endif  // HOTRACK_ENERGY_COVERAGE_KERNEL_TYPES_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "energy/coverage_kernel.cc"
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

constexpr int kModel = kHandNumGaussians;
// Shares below e^−17 ≈ 4.1e-8 of the nearest Gaussian's are left out (the reference leaves out
// those below e^−30): the sum holds the nearest Gaussian's share, exp(0) = 1, and half a float
// ulp of 1 is 6e-8, so float could not add them anyway (their total moves s by under
// τ · 1.2e-6). Cutting here rather than at 30 lets a whole vector skip the exp of a model
// Gaussian about twice as often (in the rendered test frames' data, in image order, 53–65 % of
// them instead of 16–40 %; data in random order, as energy_bench's, rarely skip), and keeps exp
// away from the subnormals that cost the processor a microcode assist each.
constexpr float kMaxExponent = 17.0f;
// Float sums over data run over this many vectors before they go into double.
constexpr std::size_t kBlockVectors = 64;
// The screen checks every this many model Gaussians whether a whole vector is inside.
constexpr int kScreenCheck = 5;
// Where the lanes after the last compacted data Gaussian are put (origin-relative, mm): far from
// every model Gaussian, so that no lane divides by a zero distance. They are masked out.
constexpr float kFarAway = 1e4f;

// Pass 1: writes the origin-relative means of the data inside no model Gaussian to sx, sy, sz
// (each with room for data.count + one vector) and returns their number.
template <class D>
std::size_t Screen(D d, const GaussianArrays& data, const CoverageModel& m, float* sx, float* sy,
                   float* sz) {
  using V = hn::Vec<D>;
  const std::size_t n = hn::Lanes(d);
  const std::size_t count = static_cast<std::size_t>(data.count);
  const std::size_t padded = std::max(static_cast<std::size_t>(data.padded), count);
  const V ox = hn::Set(d, m.origin[0]), oy = hn::Set(d, m.origin[1]), oz = hn::Set(d, m.origin[2]);
  std::size_t kept = 0;
  for (std::size_t j = 0; j < count; j += n) {
    const std::size_t rest = std::min(n, count - j);
    V x, y, z;
    if (j + n <= padded) {
      x = hn::LoadU(d, data.x + j), y = hn::LoadU(d, data.y + j), z = hn::LoadU(d, data.z + j);
    } else {
      x = LoadPartial(d, data.x + j, rest), y = LoadPartial(d, data.y + j, rest);
      z = LoadPartial(d, data.z + j, rest);
    }
    x = hn::Sub(x, ox), y = hn::Sub(y, oy), z = hn::Sub(z, oz);
    // Lanes past the data count start "inside": never kept.
    auto inside = hn::Not(hn::FirstN(d, rest));
    for (int i = 0; i < kModel; ++i) {
      const V dx = hn::Sub(x, hn::Set(d, m.x[i]));
      const V dy = hn::Sub(y, hn::Set(d, m.y[i]));
      const V dz = hn::Sub(z, hn::Set(d, m.z[i]));
      const V d2 = hn::MulAdd(dz, dz, hn::MulAdd(dy, dy, hn::Mul(dx, dx)));
      inside = hn::Or(inside, hn::Le(d2, hn::Set(d, m.sigma2[i])));
      if (i % kScreenCheck == kScreenCheck - 1 && hn::AllTrue(d, inside)) break;
    }
    const auto outside = hn::Not(inside);
    hn::CompressStore(x, outside, d, sx + kept);
    hn::CompressStore(y, outside, d, sy + kept);
    kept += hn::CompressStore(z, outside, d, sz + kept);
  }
  return kept;
}

// Passes 2–4 over the `kept` compacted data (whole vectors readable: the caller fills one vector
// after them with kFarAway). Adds Σ ρ to out->value and, with kGrad, ∂/∂μ_i to out->grad.
template <bool kGrad, class D>
void SoftMinimum(D d, const CoverageModel& m, const float* sx, const float* sy, const float* sz,
                 std::size_t kept, CoverageSums* out) {
  using V = hn::Vec<D>;
  const std::size_t n = hn::Lanes(d);
  constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(float);
  static_assert(kMaxLanes <= kScratchLanes, "the scratch has one vector after the data");
  // One vector of data: per model Gaussian its gap, 1/r and share, lane by lane.
  HWY_ALIGN float gap[kModel * kMaxLanes];
  HWY_ALIGN float inv_r[kGrad ? kModel * kMaxLanes : 1];
  HWY_ALIGN float share[kGrad ? kModel * kMaxLanes : 1];
  // Σ k_i (d − μ_i) per lane over the current block: x, y, z per model Gaussian.
  HWY_ALIGN float acc[kGrad ? 3 * kModel * kMaxLanes : 1];
  if (kGrad) std::fill(acc, acc + 3 * kModel * n, 0.0f);
  const V tau = hn::Set(d, m.tau), inv_tau = hn::Set(d, m.inv_tau), c2 = hn::Set(d, m.c2);
  const V two_c4 = hn::Set(d, 2.0f * m.c2 * m.c2);
  const V min_exponent = hn::Set(d, -kMaxExponent);
  V value = hn::Zero(d);
  auto flush = [&] {
    out->value += Sum(d, value);
    value = hn::Zero(d);
    if (!kGrad) return;
    // acc holds Σ k (d − μ); ∂g/∂μ = (μ − d)/r, hence the sign.
    for (int c = 0; c < 3 * kModel; ++c) {
      out->grad[std::size_t(c)] -= Sum(d, hn::Load(d, acc + std::size_t(c) * n));
    }
    std::fill(acc, acc + 3 * kModel * n, 0.0f);
  };
  std::size_t in_block = 0;
  for (std::size_t j = 0; j < kept; j += n) {
    const auto valid = hn::FirstN(d, kept - j);
    const V x = hn::LoadU(d, sx + j), y = hn::LoadU(d, sy + j), z = hn::LoadU(d, sz + j);
    // 2. gaps and their minimum.
    V low = hn::Set(d, HUGE_VALF);
    for (int i = 0; i < kModel; ++i) {
      const V dx = hn::Sub(x, hn::Set(d, m.x[i]));
      const V dy = hn::Sub(y, hn::Set(d, m.y[i]));
      const V dz = hn::Sub(z, hn::Set(d, m.z[i]));
      const V d2 = hn::MulAdd(dz, dz, hn::MulAdd(dy, dy, hn::Mul(dx, dx)));
      const V ir = ReciprocalSqrt(d, d2);
      const V g = hn::MulSub(d2, ir, hn::Set(d, m.sigma[i]));  // r − σ, r = d² / r
      low = hn::Min(low, g);
      hn::Store(g, d, gap + std::size_t(i) * n);
      if (kGrad) hn::Store(ir, d, inv_r + std::size_t(i) * n);
    }
    // 3. the soft minimum. A model Gaussian too far from every lane's nearest one skips its
    // exp (and its gradient below): data in image order are neighbours, so this is common.
    V sum = hn::Zero(d);
    bool far[kModel];
    for (int i = 0; i < kModel; ++i) {
      const V exponent = hn::Mul(hn::Sub(low, hn::Load(d, gap + std::size_t(i) * n)), inv_tau);
      const auto near = hn::Ge(exponent, min_exponent);
      far[i] = hn::AllFalse(d, near);
      if (far[i]) continue;
      const V e = hn::IfThenElseZero(near, hn::Exp(d, hn::Max(exponent, min_exponent)));
      sum = hn::Add(sum, e);
      if (kGrad) hn::Store(e, d, share + std::size_t(i) * n);
    }
    const V s = hn::NegMulAdd(tau, hn::Log(d, sum), low);
    const auto active = hn::And(valid, hn::Gt(s, hn::Zero(d)));
    const V s2 = hn::Mul(s, s);
    const V q = hn::Add(s2, c2);
    value = hn::Add(value, hn::IfThenElseZero(active, hn::Div(hn::Mul(c2, s2), q)));
    // 4. ∂ρ/∂s = 2 s c⁴ / q², ∂s/∂g_i = share_i / Σ, ∂g_i/∂μ_i = (μ_i − d) / r_i.
    if (kGrad && !hn::AllFalse(d, active)) {
      const V ds =
          hn::IfThenElseZero(active, hn::Div(hn::Mul(s, two_c4), hn::Mul(hn::Mul(q, q), sum)));
      for (int i = 0; i < kModel; ++i) {
        if (far[i]) continue;
        const std::size_t at = std::size_t(i) * n;
        const V k = hn::Mul(ds, hn::Mul(hn::Load(d, share + at), hn::Load(d, inv_r + at)));
        float* a = acc + 3 * at;
        hn::Store(hn::MulAdd(k, hn::Sub(x, hn::Set(d, m.x[i])), hn::Load(d, a)), d, a);
        hn::Store(hn::MulAdd(k, hn::Sub(y, hn::Set(d, m.y[i])), hn::Load(d, a + n)), d, a + n);
        hn::Store(hn::MulAdd(k, hn::Sub(z, hn::Set(d, m.z[i])), hn::Load(d, a + 2 * n)), d,
                  a + 2 * n);
      }
    }
    if (++in_block == kBlockVectors) {
      flush();
      in_block = 0;
    }
  }
  flush();
}

void CoverageSumsImpl(const GaussianArrays& data, const CoverageModel& model, bool with_gradient,
                      float* scratch, std::size_t stride, CoverageSums* out) {
  const hn::ScalableTag<float> d;
  float* sx = scratch;
  float* sy = scratch + stride;
  float* sz = scratch + 2 * stride;
  const std::size_t kept = Screen(d, data, model, sx, sy, sz);
  for (std::size_t k = kept; k < kept + hn::Lanes(d); ++k) sx[k] = sy[k] = sz[k] = kFarAway;
  if (with_gradient) {
    SoftMinimum<true>(d, model, sx, sy, sz, kept, out);
  } else {
    SoftMinimum<false>(d, model, sx, sy, sz, kept, out);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace internal
}  // namespace hotrack
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hotrack {
namespace internal {

HWY_EXPORT(CoverageSumsImpl);

void coverageSums(const GaussianArrays& data, const IsotropicGaussian* model, double tau, double c2,
                  bool with_gradient, CoverageSums* out) {
  *out = CoverageSums();
  if (data.count <= 0) return;
  CoverageModel m;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int i = 0; i < kHandNumGaussians; ++i) centre += model[i].mean;
  centre /= kHandNumGaussians;
  for (int a = 0; a < 3; ++a) m.origin[a] = static_cast<float>(centre[a]);
  for (int i = 0; i < kHandNumGaussians; ++i) {
    const IsotropicGaussian& g = model[i];
    m.x[i] = static_cast<float>(g.mean.x() - double(m.origin[0]));
    m.y[i] = static_cast<float>(g.mean.y() - double(m.origin[1]));
    m.z[i] = static_cast<float>(g.mean.z() - double(m.origin[2]));
    m.sigma[i] = static_cast<float>(g.sigma);
    m.sigma2[i] = static_cast<float>(g.sigma * g.sigma);
  }
  m.tau = static_cast<float>(tau);
  m.inv_tau = static_cast<float>(1.0 / tau);
  m.c2 = static_cast<float>(c2);
  // The compacted data: x, y, z of up to data.count entries and one vector more each. Reused per
  // thread and grown in large steps: the tracker evaluates E_d many times per frame.
  const std::size_t stride = std::size_t(data.count) + kScratchLanes;
  thread_local std::vector<float> scratch;
  if (scratch.size() < 3 * stride) {
    scratch.resize(std::max({3 * stride, 2 * scratch.size(), std::size_t(3 * 4096)}));
  }
  HWY_DYNAMIC_DISPATCH(CoverageSumsImpl)(data, m, with_gradient, scratch.data(), stride, out);
}

}  // namespace internal
}  // namespace hotrack
#endif  // HWY_ONCE

// energy/simd_common-inl.h — small Highway helpers shared by the SIMD energy kernels
// (pair_kernels.cc, coverage_kernel.cc). Included once per target from inside their
// foreach_target loop, after <hwy/highway.h>: the toggled guard below is Highway's idiom for
// headers compiled for every target.
#if defined(HOTRACK_ENERGY_SIMD_COMMON_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef HOTRACK_ENERGY_SIMD_COMMON_INL_H_
#undef HOTRACK_ENERGY_SIMD_COMMON_INL_H_
#else
#define HOTRACK_ENERGY_SIMD_COMMON_INL_H_
#endif

#include <hwy/highway.h>

#include <cstddef>

HWY_BEFORE_NAMESPACE();
namespace hotrack {
namespace internal {
namespace HWY_NAMESPACE {
namespace simd = hwy::HWY_NAMESPACE;

// 1/sqrt(s) to about 1e-7 relative: the hardware estimate (12 or 14 bits) and one Newton step.
// SCALAR's estimate is a bit trick of 1e-3 accuracy, so there the exact form is used.
template <class D, class V>
HWY_INLINE V ReciprocalSqrt(D d, V s) {
#if HWY_TARGET == HWY_SCALAR
  return simd::Div(simd::Set(d, 1.0f), simd::Sqrt(s));
#else
  // r = r0 + r0 (1/2 − s r0²/2): the small correction is formed apart from r0, so its rounding
  // hardly matters (with SSE4's 12-bit estimate this halved the tests' worst error compared
  // with r0 (3/2 − s r0²/2)).
  const V r0 = simd::ApproximateReciprocalSqrt(s);
  const V half_s = simd::Mul(s, simd::Set(d, 0.5f));
  const V correction = simd::NegMulAdd(half_s, simd::Mul(r0, r0), simd::Set(d, 0.5f));
  return simd::MulAdd(r0, correction, r0);
#endif
}

// The first `rest` lanes from p, zeros after: for a partial last vector. Copied through an
// aligned buffer because Highway 1.0's MaskedLoad on SSE4 reads a whole aligned vector.
template <class D, typename T>
HWY_INLINE simd::Vec<D> LoadPartial(D d, const T* p, std::size_t rest) {
  HWY_ALIGN T buffer[HWY_MAX_BYTES / sizeof(T)] = {};
  for (std::size_t k = 0; k < rest; ++k) buffer[k] = p[k];
  return simd::Load(d, buffer);
}

// The sum of v's lanes, in double.
template <class D, class V>
HWY_INLINE double Sum(D d, V v) {
  return static_cast<double>(simd::GetLane(simd::SumOfLanes(d, v)));
}

}  // namespace HWY_NAMESPACE
}  // namespace internal
}  // namespace hotrack
HWY_AFTER_NAMESPACE();

#endif  // HOTRACK_ENERGY_SIMD_COMMON_INL_H_

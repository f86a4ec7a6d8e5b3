// energy/coverage_kernel.h — the hot loop of E_d, the data-coverage term (DataCoverageTerm,
// hotrack/energy.h): every hand data Gaussian against the 30 hand model Gaussians. Single
// precision, lanes over data Gaussians, compiled for several SIMD targets with Google Highway and
// dispatched at run time like the pair kernels (pair_kernels.h); coverageSumsReference
// (reference_kernels.h) is the same sum in double, one data Gaussian at a time.
//
// Precision: per data Gaussian in float (means relative to a point near the hand, so that the
// differences keep float's digits), sums over data in float within blocks of vectors and in
// double across them; value and gradient agree with the double reference to about 1e-5 relative
// (tests/energy/coverage_kernel_test.cc checks every compiled target).
#pragma once

#include <array>

#include "energy/pair_kernels.h"
#include "hotrack/hand_model.h"
#include "hotrack/scene.h"

namespace hotrack::internal {

/// The sums E_d is made of, before the 1/N and the term's weight.
struct CoverageSums {
  /// Σ_j ρ(max(0, s_j)) over the data Gaussians j < data.count, with
  ///   g_ij = |d_j − μ_i| − σ_i,  m_j = min_i g_ij,
  ///   s_j  = m_j − τ log Σ_i exp(−(g_ij − m_j)/τ)  (terms with g_ij − m_j > 30τ left out; the
  ///        float kernel also leaves out those over 17τ, which float cannot add to the sum),
  ///   ρ(s) = c² s² / (s² + c²).
  /// A data Gaussian inside some model Gaussian (|d_j − μ_i| <= σ_i) adds exactly 0.
  double value = 0;
  /// ∂value/∂μ_i, three per model Gaussian (x, y, z); zeros when the gradient was not asked for.
  std::array<double, 3 * kHandNumGaussians> grad{};
};

/// The sums for the data means (data.x/y/z, count; the data's σ and weights are not read) against
/// the 30 hand Gaussians `model` (mean, sigma; weight not read), τ = tau and c² = c2. With
/// with_gradient false only value is computed. Uses a per-thread scratch buffer, grown in large
/// steps, so it does not allocate once the thread has seen its largest data count.
void coverageSums(const GaussianArrays& data, const IsotropicGaussian* model, double tau, double c2,
                  bool with_gradient, CoverageSums* out);

}  // namespace hotrack::internal

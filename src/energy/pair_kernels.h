// energy/pair_kernels.h — the hot loops of the alignment term E_a (Eq. 5) and the semantic term
// E_s (Eq. 6–7): every model Gaussian against every data Gaussian, in structure-of-arrays single
// precision with a vectorised exp. Compiled for several SIMD targets with Google Highway and
// dispatched at run time (AVX-512, AVX2, SSE4, scalar), so the shared library runs on any x86-64.
//
// Precision: lanes are accumulated in float within a row and summed into double per row; the
// result agrees with a double-precision reference to about 1e-5 relative (tests/energy/
// pair_kernels_test.cc checks every compiled target).
#pragma once

#include <cstdint>
#include <vector>

namespace hotrack {
namespace internal {

/// A set of Gaussians as parallel float arrays of `padded` entries (a multiple of 16, >= count).
/// Entries from count to padded must have weight 0, sigma2 1 and finite means (DataMixture's
/// padding does this), so a kernel may run over whole vectors. label / probability are only
/// read by the semantic kernel, and only for the column (data) side.
struct GaussianArrays {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  const float* sigma2 = nullptr;  ///< σ², mm²
  const float* weight = nullptr;  ///< w
  const std::uint8_t* label = nullptr;
  const float* probability = nullptr;
  /// Optional double-precision copies of the means (the posed model has them): only the
  /// reference loops read them, so that kReference is double precision end to end.
  const double* x_double = nullptr;
  const double* y_double = nullptr;
  const double* z_double = nullptr;
  int count = 0;
  int padded = 0;
};

/// The closed-form overlap of two unnormalised isotropic Gaussians,
///   O_ij = ∫ exp(−|x−μi|²/2σi²) exp(−|x−μj|²/2σj²) dx
///        = (2π σi² σj² / s)^{3/2} · exp(−|μi − μj|² / 2s),   s = σi² + σj².
/// For each row i < rows.count (rows' weights are not applied):
///   value[i]        = Σ_j w_j O_ij                       over the columns j < cols.padded
///   grad[3i + 0..2] = ∂value[i]/∂μ_i = Σ_j w_j O_ij (μ_j − μ_i) / s
/// grad may be null (value only; the kernel then skips the gradient work).
/// Pairs with |μi − μj|² / 2s > 70 count as exactly 0 (below e⁻⁷⁰ ≈ 4·10⁻³¹ of their peak):
/// their exp would be a subnormal float, which the processor computes very slowly.
void overlapRows(const GaussianArrays& rows, const GaussianArrays& cols, double* value,
                 double* grad);

/// The semantic attraction of Eq. (6)–(7) for each row (model Gaussian) i < rows.count with
/// label row_labels[i] (a PartLabel value), against the columns (data) with their label and
/// probability:
///   value[i] = Σ_j α_ij d_ij²,  α_ij = (1 − d_ij / r_max) p_j  when match(l_i, l_j) and
///              d_ij <= r_max, else 0;   d_ij = |μ_i − μ_j|
///   grad[3i + 0..2] = ∂value[i]/∂μ_i = Σ_j [α_ij ≠ 0] p_j (2 − 3 d_ij / r_max) (μ_i − μ_j)
/// match(l_i, l_j): l_j == l_i, or l_j == kDataLabelHand (9) and l_i is a hand part
/// (kPalm 2 … kLittle 7). Padding columns have probability 0 and so add nothing.
/// grad may be null.
void semanticRows(const GaussianArrays& rows, const std::uint8_t* row_labels,
                  const GaussianArrays& cols, float r_max, double* value, double* grad);

/// The floor the benchmarks compare against: Σ exp(x_k) over n floats with the same vectorised
/// exp, on the same dispatched target. n need not be a multiple of the vector length.
double expSum(const float* x, int n);

/// The name of the SIMD target the kernels dispatch to right now ("AVX3", "AVX2", "SSE4",
/// "EMU128", "SCALAR", …), as Highway names it.
const char* activeKernelTarget();

/// The Highway targets compiled into the library that this processor supports (bit values of
/// HWY_TARGETS), best first. A test forces each in turn with forceKernelTarget.
std::vector<std::int64_t> availableKernelTargets();

/// Restricts dispatch to one target (a value from availableKernelTargets), or back to the best
/// one with 0. For tests and benchmarks; not thread-safe with concurrent kernel calls.
void forceKernelTarget(std::int64_t target);

/// The name of a target value ("AVX2", …).
const char* kernelTargetName(std::int64_t target);

}  // namespace internal
}  // namespace hotrack

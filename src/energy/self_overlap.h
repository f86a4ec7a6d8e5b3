// energy/self_overlap.h — ∫ M² of one data mixture, the sum behind dataSelfOverlap
// (hotrack/energy.h): every pair of its Gaussians, or only the pairs near enough to matter.
#pragma once

#include "energy/pair_kernels.h"

namespace hotrack::internal {

/// Σ_i Σ_j w_i w_j O_ij over all ordered pairs (i = j included) of a's Gaussians i, j < a.count,
/// O_ij the overlap of pair_kernels.h computed by overlapRows, but only for pairs in the same or
/// adjacent cells of a uniform grid of side selfOverlapCellSize(max σ²): the others are at least
/// that far apart, where O_ij is below kSelfOverlapCutoff of its peak. Per-thread scratch, grown
/// in large steps: no allocation once the thread has seen its largest mixture.
double selfOverlapGrid(const GaussianArrays& a);

/// The same sum over every pair: one overlapRows of the mixture against itself (O(n²); the
/// reference for tests and benchmarks).
double selfOverlapAllPairs(const GaussianArrays& a);

/// The fraction of its peak (the pair at one point) below which a pair's overlap is dropped:
/// O_ij ∝ exp(−d²/2s), s = σi² + σj², so pairs farther apart than √(2 s ln(1/cutoff)) are.
inline constexpr double kSelfOverlapCutoff = 1e-7;

/// The grid's cell side for a mixture whose largest σ² is max_sigma2: the distance beyond which
/// the widest possible pair (s = 2 max σ²) is below kSelfOverlapCutoff, 2 σ_max √(ln 10⁷) ≈
/// 8.03 σ_max.
double selfOverlapCellSize(double max_sigma2);

}  // namespace hotrack::internal

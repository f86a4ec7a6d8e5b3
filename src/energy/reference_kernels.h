// energy/reference_kernels.h — the pair loops of pair_kernels.h and E_d's loop of
// coverage_kernel.h in plain double precision, one pair at a time. EnergyPrecision::kReference
// uses them, and the tests compare the SIMD kernels with them.
#pragma once

#include "energy/coverage_kernel.h"
#include "energy/pair_kernels.h"

namespace hotrack::internal {

/// overlapRows (pair_kernels.h) in double precision.
void overlapRowsReference(const GaussianArrays& rows, const GaussianArrays& cols, double* value,
                          double* grad);

/// semanticRows (pair_kernels.h) in double precision.
void semanticRowsReference(const GaussianArrays& rows, const std::uint8_t* row_labels,
                           const GaussianArrays& cols, double r_max, double* value, double* grad);

/// coverageSums (coverage_kernel.h) in double precision, one data Gaussian at a time: the loop
/// E_d had before it was vectorised.
void coverageSumsReference(const GaussianArrays& data, const IsotropicGaussian* model, double tau,
                           double c2, bool with_gradient, CoverageSums* out);

/// The overlap integral O_ij of two unnormalised isotropic Gaussians (pair_kernels.h).
double gaussianOverlap(double dist2, double sigma2_i, double sigma2_j);

/// match(l_i, l_j) of the semantic term: equal labels, or a hand part against kDataLabelHand.
bool semanticLabelsMatch(std::uint8_t model_label, std::uint8_t data_label);

}  // namespace hotrack::internal

// E_d, the data-coverage term (hotrack/energy.h): each hand data Gaussian against the soft
// minimum of its gaps to the 30 hand Gaussians, through a robust loss. The loop over data and
// model Gaussians is coverageSums (coverage_kernel.h, SIMD float) or, with
// EnergyPrecision::kReference, coverageSumsReference (reference_kernels.h, double).
#include "energy/coverage_kernel.h"
#include "energy/posed_scene.h"
#include "energy/reference_kernels.h"
#include "energy/terms.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

DataCoverageTerm::DataCoverageTerm(const EnergyOptions& options)
    : tau_(options.coverage_softness_mm),
      c2_(options.coverage_outlier_mm * options.coverage_outlier_mm),
      precision_(options.precision) {}

double DataCoverageTerm::accumulate(const internal::PosedScene& scene, double weight,
                                    internal::SceneGradient* gradient) {
  const internal::GaussianArrays data = scene.handData();
  if (data.count == 0) return 0.0;
  const IsotropicGaussian* model = scene.hand().gaussians.data();
  internal::CoverageSums sums;
  if (precision_ == EnergyPrecision::kReference) {
    internal::coverageSumsReference(data, model, tau_, c2_, gradient != nullptr, &sums);
  } else {
    internal::coverageSums(data, model, tau_, c2_, gradient != nullptr, &sums);
  }
  const double inv_n = 1.0 / data.count;
  if (gradient != nullptr) {
    const double scale = weight * inv_n;
    for (int i = 0; i < kHandNumGaussians; ++i) {
      double* out = gradient->handMean(i);
      for (int a = 0; a < 3; ++a) out[a] += scale * sums.grad[std::size_t(3 * i + a)];
    }
  }
  return inv_n * sums.value;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

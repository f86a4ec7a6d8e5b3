// E_d, the data-coverage term (hotrack/energy.h): each hand data Gaussian against the soft
// minimum of its gaps to the 30 hand Gaussians, through a robust loss.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "energy/posed_scene.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

DataCoverageTerm::DataCoverageTerm(const EnergyOptions& options)
    : tau_(options.coverage_softness_mm),
      c2_(options.coverage_outlier_mm * options.coverage_outlier_mm) {}

double DataCoverageTerm::accumulate(const internal::PosedScene& scene, double weight,
                                    internal::SceneGradient* gradient) {
  const internal::GaussianArrays data = scene.handData();
  if (data.count == 0) return 0.0;
  const HandKinematics& hand = scene.hand();
  // Gaussians whose gap exceeds the smallest by more than this add < e⁻³⁰ to the soft
  // minimum's sum: skipped, in the value and the gradient alike.
  const double skip = 30.0 * tau_;
  const double inv_n = 1.0 / data.count;
  double total = 0;
  std::array<double, kHandNumGaussians> gap{}, dist{}, share{};
  for (int j = 0; j < data.count; ++j) {
    const Eigen::Vector3d d(data.x[j], data.y[j], data.z[j]);
    // Inside some Gaussian's σ: s_j <= min_i g_ij <= 0 costs nothing. Most of a tracked
    // frame's data are, so this is tested first, on squared distances, stopping at the first.
    bool inside = false;
    for (int i = 0; i < kHandNumGaussians && !inside; ++i) {
      const IsotropicGaussian& g = hand.gaussians[std::size_t(i)];
      dist[std::size_t(i)] = (d - g.mean).squaredNorm();
      inside = dist[std::size_t(i)] <= g.sigma * g.sigma;
    }
    if (inside) continue;
    double m = HUGE_VAL;
    for (int i = 0; i < kHandNumGaussians; ++i) {
      dist[std::size_t(i)] = std::sqrt(dist[std::size_t(i)]);
      gap[std::size_t(i)] = dist[std::size_t(i)] - hand.gaussians[std::size_t(i)].sigma;
      m = std::min(m, gap[std::size_t(i)]);
    }
    double sum = 0;
    for (int i = 0; i < kHandNumGaussians; ++i) {
      const double over = gap[std::size_t(i)] - m;
      share[std::size_t(i)] = over > skip ? 0.0 : std::exp(-over / tau_);
      sum += share[std::size_t(i)];
    }
    const double s = m - tau_ * std::log(sum);
    if (s <= 0.0) continue;
    const double q = s * s + c2_;
    total += c2_ * s * s / q;
    if (gradient == nullptr) continue;
    // ∂ρ/∂s = 2 s c⁴ / q²; ∂s/∂μ_i = share_i / sum · (μ_i − d) / |μ_i − d|.
    const double ds = weight * inv_n * 2.0 * s * c2_ * c2_ / (q * q) / sum;
    for (int i = 0; i < kHandNumGaussians; ++i) {
      const double r = dist[std::size_t(i)];
      if (share[std::size_t(i)] == 0.0 || r <= 0.0) continue;
      const double k = ds * share[std::size_t(i)] / r;
      const Eigen::Vector3d& mu = hand.gaussians[std::size_t(i)].mean;
      double* out = gradient->handMean(i);
      for (int a = 0; a < 3; ++a) out[a] += k * (mu[a] - d[a]);
    }
  }
  return inv_n * total;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

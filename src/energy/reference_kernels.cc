#include "energy/reference_kernels.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "hotrack/data_mixture.h"
#include "hotrack/scene.h"

namespace hotrack::internal {
namespace {

// Mean k of a set, in double when the set has double copies.
double meanX(const GaussianArrays& a, int k) { return a.x_double ? a.x_double[k] : a.x[k]; }
double meanY(const GaussianArrays& a, int k) { return a.y_double ? a.y_double[k] : a.y[k]; }
double meanZ(const GaussianArrays& a, int k) { return a.z_double ? a.z_double[k] : a.z[k]; }

}  // namespace

double gaussianOverlap(double dist2, double sigma2_i, double sigma2_j) {
  constexpr double kTwoPi = 6.283185307179586;
  const double s = sigma2_i + sigma2_j;
  const double q = kTwoPi * sigma2_i * sigma2_j / s;
  return q * std::sqrt(q) * std::exp(-dist2 / (2.0 * s));
}

bool semanticLabelsMatch(std::uint8_t model_label, std::uint8_t data_label) {
  if (model_label == data_label) return true;
  const bool hand_part = model_label >= static_cast<std::uint8_t>(PartLabel::kPalm) &&
                         model_label <= static_cast<std::uint8_t>(PartLabel::kLittle);
  return hand_part && data_label == kDataLabelHand;
}

void overlapRowsReference(const GaussianArrays& rows, const GaussianArrays& cols, double* value,
                          double* grad) {
  for (int i = 0; i < rows.count; ++i) {
    double v = 0, gx = 0, gy = 0, gz = 0;
    for (int j = 0; j < cols.padded; ++j) {
      const double dx = meanX(cols, j) - meanX(rows, i);
      const double dy = meanY(cols, j) - meanY(rows, i);
      const double dz = meanZ(cols, j) - meanZ(rows, i);
      const double s = double(rows.sigma2[i]) + cols.sigma2[j];
      const double o =
          cols.weight[j] * gaussianOverlap(dx * dx + dy * dy + dz * dz, rows.sigma2[i], cols.sigma2[j]);
      v += o;
      gx += o * dx / s;
      gy += o * dy / s;
      gz += o * dz / s;
    }
    value[i] = v;
    if (grad != nullptr) {
      grad[3 * i] = gx;
      grad[3 * i + 1] = gy;
      grad[3 * i + 2] = gz;
    }
  }
}

void semanticRowsReference(const GaussianArrays& rows, const std::uint8_t* row_labels,
                           const GaussianArrays& cols, double r_max, double* value, double* grad) {
  for (int i = 0; i < rows.count; ++i) {
    double v = 0, gx = 0, gy = 0, gz = 0;
    for (int j = 0; j < cols.padded; ++j) {
      if (!semanticLabelsMatch(row_labels[i], cols.label[j])) continue;
      const double dx = meanX(rows, i) - meanX(cols, j);
      const double dy = meanY(rows, i) - meanY(cols, j);
      const double dz = meanZ(rows, i) - meanZ(cols, j);
      const double d2 = dx * dx + dy * dy + dz * dz;
      const double d = std::sqrt(d2);
      if (d > r_max) continue;
      const double p = cols.probability[j];
      v += (1.0 - d / r_max) * p * d2;
      const double f = p * (2.0 - 3.0 * d / r_max);
      gx += f * dx;
      gy += f * dy;
      gz += f * dz;
    }
    value[i] = v;
    if (grad != nullptr) {
      grad[3 * i] = gx;
      grad[3 * i + 1] = gy;
      grad[3 * i + 2] = gz;
    }
  }
}

void coverageSumsReference(const GaussianArrays& data, const IsotropicGaussian* model, double tau,
                           double c2, bool with_gradient, CoverageSums* out) {
  *out = CoverageSums();
  // Gaussians whose gap exceeds the smallest by more than this add < e⁻³⁰ to the soft
  // minimum's sum: skipped, in the value and the gradient alike.
  const double skip = 30.0 * tau;
  std::array<double, kHandNumGaussians> gap{}, dist{}, share{};
  for (int j = 0; j < data.count; ++j) {
    const Eigen::Vector3d d(data.x[j], data.y[j], data.z[j]);
    // Inside some Gaussian's σ: s_j <= min_i g_ij <= 0 costs nothing (a third of a rendered
    // frame's data at the true pose), so this is tested first, on squared distances, stopping
    // at the first.
    bool inside = false;
    for (int i = 0; i < kHandNumGaussians && !inside; ++i) {
      const IsotropicGaussian& g = model[i];
      dist[std::size_t(i)] = (d - g.mean).squaredNorm();
      inside = dist[std::size_t(i)] <= g.sigma * g.sigma;
    }
    if (inside) continue;
    double m = HUGE_VAL;
    for (int i = 0; i < kHandNumGaussians; ++i) {
      dist[std::size_t(i)] = std::sqrt(dist[std::size_t(i)]);
      gap[std::size_t(i)] = dist[std::size_t(i)] - model[i].sigma;
      m = std::min(m, gap[std::size_t(i)]);
    }
    double sum = 0;
    for (int i = 0; i < kHandNumGaussians; ++i) {
      const double over = gap[std::size_t(i)] - m;
      share[std::size_t(i)] = over > skip ? 0.0 : std::exp(-over / tau);
      sum += share[std::size_t(i)];
    }
    const double s = m - tau * std::log(sum);
    if (s <= 0.0) continue;
    const double q = s * s + c2;
    out->value += c2 * s * s / q;
    if (!with_gradient) continue;
    // ∂ρ/∂s = 2 s c⁴ / q²; ∂s/∂μ_i = share_i / sum · (μ_i − d) / |μ_i − d|.
    const double ds = 2.0 * s * c2 * c2 / (q * q) / sum;
    for (int i = 0; i < kHandNumGaussians; ++i) {
      const double r = dist[std::size_t(i)];
      if (share[std::size_t(i)] == 0.0 || r <= 0.0) continue;
      const double k = ds * share[std::size_t(i)] / r;
      const Eigen::Vector3d& mu = model[i].mean;
      for (int a = 0; a < 3; ++a) out->grad[std::size_t(3 * i + a)] += k * (mu[a] - d[a]);
    }
  }
}

}  // namespace hotrack::internal

// E_f and E_fh, the silhouette terms (hotrack/energy.h): visible object Gaussians and all hand
// Gaussians must project inside the foreground. Bilinear in the signed distance image; its gradient is that of the
// interpolation, so it is exact for the energy as evaluated.
#include <algorithm>
#include <cmath>

#include "energy/posed_scene.h"
#include "energy/terms.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

// The signed distance at (u, v) (pixel centres at integers) and its gradient, clamped to the
// image (outside it counts as its border, which is background for any framed hand).
double sampleBilinear(const float* s, int w, int h, double u, double v, double* du, double* dv) {
  const double uc = std::clamp(u, 0.0, double(w - 1) - 1e-9);
  const double vc = std::clamp(v, 0.0, double(h - 1) - 1e-9);
  const int x0 = static_cast<int>(uc), y0 = static_cast<int>(vc);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double ax = uc - x0, ay = vc - y0;
  const double s00 = s[std::size_t(y0) * w + x0], s10 = s[std::size_t(y0) * w + x1];
  const double s01 = s[std::size_t(y1) * w + x0], s11 = s[std::size_t(y1) * w + x1];
  const double top = s00 + ax * (s10 - s00), bottom = s01 + ax * (s11 - s01);
  const bool inside_u = u == uc, inside_v = v == vc;
  *du = inside_u ? (1 - ay) * (s10 - s00) + ay * (s11 - s01) : 0.0;
  *dv = inside_v ? bottom - top : 0.0;
  return top + ay * (bottom - top);
}

// One Gaussian's share w·r², r = κσ − s·z/f (mm): how far its disc of radius κσ reaches out of
// the silhouette; its ∂/∂μ added to out (scaled by `weight`).
double discOutside(const float* sdf, const CameraIntrinsics& cam, const Eigen::Vector3d& m,
                   double sigma, double w, double kappa, double weight, double* out) {
  if (w <= 0 || m.z() <= 1.0) return 0.0;
  const double f = 0.5 * (cam.fx + cam.fy);
  const double iz = 1.0 / m.z();
  const double u = cam.fx * m.x() * iz + cam.cx, v = cam.fy * m.y() * iz + cam.cy;
  double su = 0, sv = 0;
  const double s = sampleBilinear(sdf, cam.width, cam.height, u, v, &su, &sv);
  const double r = kappa * sigma - s * m.z() / f;
  if (r <= 0) return 0.0;
  if (out != nullptr) {
    // ∂r/∂μ = −(z/f)(s_u ∂u/∂μ + s_v ∂v/∂μ) − (s/f) ∂z/∂μ.
    const double k = -m.z() / f;
    const double gx = k * su * cam.fx * iz;
    const double gy = k * sv * cam.fy * iz;
    const double gz = k * (-su * cam.fx * m.x() * iz * iz - sv * cam.fy * m.y() * iz * iz) - s / f;
    const double c = weight * 2.0 * w * r;
    out[0] += c * gx;
    out[1] += c * gy;
    out[2] += c * gz;
  }
  return w * r * r;
}

bool hasSilhouette(const EnergyInputs& in) {
  return in.silhouette_distance_px != nullptr && in.silhouette_camera.width >= 2 &&
         in.silhouette_camera.height >= 2;
}

}  // namespace

double SilhouetteTerm::accumulate(const internal::PosedScene& scene, double weight,
                                  internal::SceneGradient* gradient) {
  const EnergyInputs& in = scene.inputs();
  if (!hasSilhouette(in) || !scene.hasObject()) return 0.0;
  const internal::GaussianArrays g = scene.objectArrays().arrays();
  const std::vector<Eigen::Vector3d>& means = scene.objectMeans();
  double total = 0;
  for (int i = 0; i < scene.objectCount(); ++i) {
    total += discOutside(in.silhouette_distance_px, in.silhouette_camera, means[std::size_t(i)],
                         std::sqrt(double(g.sigma2[i])), g.weight[i], kappa_, weight,
                         gradient != nullptr ? gradient->objectMean(i) : nullptr);
  }
  return total;
}

double HandSilhouetteTerm::accumulate(const internal::PosedScene& scene, double weight,
                                      internal::SceneGradient* gradient) {
  const EnergyInputs& in = scene.inputs();
  if (!hasSilhouette(in)) return 0.0;
  const HandKinematics& hand = scene.hand();
  double total = 0;
  for (int i = 0; i < kHandNumGaussians; ++i) {
    const IsotropicGaussian& g = hand.gaussians[std::size_t(i)];
    total += discOutside(in.silhouette_distance_px, in.silhouette_camera, g.mean, g.sigma, 1.0,
                         kappa_, weight, gradient != nullptr ? gradient->handMean(i) : nullptr);
  }
  return total;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

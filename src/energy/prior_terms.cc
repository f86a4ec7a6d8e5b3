// The parameter priors and the contact term: E_p (Eq. 8), E_t (Eq. 9), E_c (Eq. 10) and E_o
// (Eq. 11). Each is cheap (tens of operations); their gradients are written directly.
#include <Eigen/Core>

#include "energy/energy_common.h"
#include "energy/posed_scene.h"
#include "energy/terms.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

using internal::PosedScene;
using internal::SceneGradient;

double JointLimitTerm::accumulate(const PosedScene& scene, double weight,
                                  SceneGradient* gradient) {
  double total = 0;
  const HandModel& model = scene.handModel();
  for (int i = 0; i < kHandNumAngles; ++i) {
    const double x = scene.pose().hand.angles[std::size_t(i)];
    const HandAngleLimit& limit = model.limit(i);
    double excess = 0;
    if (x < limit.lower) excess = x - limit.lower;
    if (x > limit.upper) excess = x - limit.upper;
    total += excess * excess;
    if (gradient) gradient->params()[kHandNumGlobalDofs + i] += weight * 2.0 * excess;
  }
  return total;
}

namespace {

// |r|² of a rigid part's constant-velocity residual, r = (x − x1) − (x1 − x0), and its
// gradient with respect to the increment (translation, left rotation) at x. grad: 6 values.
double rigidResidual(const Eigen::Vector3d& t, const Eigen::Matrix3d& r, const Eigen::Vector3d& t1,
                     const Eigen::Matrix3d& r1, const Eigen::Vector3d& t0,
                     const Eigen::Matrix3d& r0, double weight, double* grad) {
  const Eigen::Vector3d rt = (t - t1) - (t1 - t0);
  const Eigen::Vector3d phi = internal::rotationLog(r * r1.transpose());
  const Eigen::Vector3d rr = phi - internal::rotationLog(r1 * r0.transpose());
  if (grad) {
    // log(exp([δ]×) R R1ᵀ) ≈ φ + J_l⁻¹(φ) δ.
    const Eigen::Vector3d gr = 2.0 * internal::inverseLeftJacobian(phi).transpose() * rr;
    for (int k = 0; k < 3; ++k) {
      grad[k] += weight * 2.0 * rt[k];
      grad[3 + k] += weight * gr[k];
    }
  }
  return rt.squaredNorm() + rr.squaredNorm();
}

}  // namespace

double TemporalTerm::accumulate(const PosedScene& scene, double weight, SceneGradient* gradient) {
  const ScenePose& x = scene.pose();
  const ScenePose& x1 = scene.inputs().previous;
  const ScenePose& x0 = scene.inputs().before_previous;
  double* g = gradient ? gradient->params() : nullptr;
  double total = rigidResidual(x.hand.translation, x.hand.rotation, x1.hand.translation,
                               x1.hand.rotation, x0.hand.translation, x0.hand.rotation, weight, g);
  for (int i = 0; i < kHandNumAngles; ++i) {
    const std::size_t k = std::size_t(i);
    const double r = (x.hand.angles[k] - x1.hand.angles[k]) - (x1.hand.angles[k] - x0.hand.angles[k]);
    total += r * r;
    if (g) g[kHandNumGlobalDofs + i] += weight * 2.0 * r;
  }
  if (scene.hasObject()) {
    total += rigidResidual(x.object.translation, x.object.rotation, x1.object.translation,
                           x1.object.rotation, x0.object.translation, x0.object.rotation, weight,
                           g ? g + kSceneObjectOffset : nullptr);
  }
  return total;
}

double ContactTerm::accumulate(const PosedScene& scene, double weight, SceneGradient* gradient) {
  const EnergyInputs& in = scene.inputs();
  double total = 0;
  for (int i = 0; i < in.touch_count; ++i) {
    const TouchConstraint& c = in.touches[i];
    if (c.object_gaussian >= scene.objectCount()) continue;
    const Eigen::Vector3d d = scene.hand().gaussians[std::size_t(c.hand_gaussian)].mean -
                              scene.objectMeans()[std::size_t(c.object_gaussian)];
    const double r = d.squaredNorm() - c.target_mm * c.target_mm;
    total += r * r;
    if (gradient) {
      const Eigen::Vector3d g = weight * 4.0 * r * d;
      double* h = gradient->handMean(c.hand_gaussian);
      double* o = gradient->objectMean(c.object_gaussian);
      for (int k = 0; k < 3; ++k) {
        h[k] += g[k];
        o[k] -= g[k];
      }
    }
  }
  return total;
}

double OcclusionTerm::accumulate(const PosedScene& scene, double weight,
                                 SceneGradient* gradient) {
  const EnergyInputs& in = scene.inputs();
  if (in.occlusion_weights == nullptr) return 0.0;
  // c_j = Σ_i (1 − f̂_i) [j ∈ H_i]: Eq. (11) regrouped by DOF.
  double c[kHandNumDofs] = {};
  const HandModel& model = scene.handModel();
  for (int i = 0; i < kHandNumGaussians; ++i) {
    const double occluded = 1.0 - double(in.occlusion_weights[i]);
    if (occluded <= 0.0) continue;
    const std::uint32_t mask = model.gaussian(i).dof_mask;
    for (int j = kHandNumGlobalDofs; j < kHandNumDofs; ++j)
      if ((mask >> j) & 1u) c[j] += occluded;
  }
  double total = 0;
  for (int j = kHandNumGlobalDofs; j < kHandNumDofs; ++j) {
    if (c[j] == 0.0) continue;
    const std::size_t a = std::size_t(j - kHandNumGlobalDofs);
    const double diff = scene.pose().hand.angles[a] - in.previous.hand.angles[a];
    total += c[j] * diff * diff;
    if (gradient) gradient->params()[j] += weight * 2.0 * c[j] * diff;
  }
  return total;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

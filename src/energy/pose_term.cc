// PoseTerm: the bridge between a user's term, written against the public PoseTermView and
// PoseTermGradient, and the library's PosedScene / SceneGradient. Keypoint gradients are chained
// here (the SceneGradient has no keypoint slots); Gaussian gradients go into the per-Gaussian
// slots that SceneGradient::chain maps onto the parameters with the other terms'.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "energy/posed_scene.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

bool finite3(const Eigen::Vector3d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

Status notFinite(const char* what, int index) {
  return invalidArgument(std::string(what) + "(" + std::to_string(index) +
                         "): the derivative is not finite");
}

Status outOfRange(const char* what, int index, int count) {
  return invalidArgument(std::string(what) + "(" + std::to_string(index) +
                         "): index out of range [0, " + std::to_string(count) + ")");
}

}  // namespace

// ---- PoseTermView ----

const EnergyInputs& PoseTermView::inputs() const { return scene_->inputs(); }
const ScenePose& PoseTermView::pose() const { return scene_->pose(); }
const HandModel& PoseTermView::handModel() const { return scene_->handModel(); }
const HandKinematics& PoseTermView::hand() const { return scene_->hand(); }
const Eigen::Vector3d& PoseTermView::keypoint(HandKeypoint k) const {
  return scene_->hand().keypoints[std::size_t(k)];
}
const std::vector<Eigen::Vector3d>& PoseTermView::objectMeans() const {
  return scene_->objectMeans();
}
bool PoseTermView::hasObject() const { return scene_->hasObject(); }

// ---- PoseTermGradient ----

Status PoseTermGradient::fail(Status error) {
  if (status_.ok()) status_ = error;
  return error;
}

Status PoseTermGradient::addParam(int param, double d_energy) {
  if (param < 0 || param >= kSceneNumParams) {
    return fail(outOfRange("addParam", param, kSceneNumParams));
  }
  if (!std::isfinite(d_energy)) return fail(notFinite("addParam", param));
  out_->params()[param] += weight_ * d_energy;
  return Status();
}

Status PoseTermGradient::addKeypoint(HandKeypoint k, const Eigen::Vector3d& d_energy) {
  const int i = static_cast<int>(k);
  if (i < 0 || i >= kHandNumKeypoints) return fail(outOfRange("addKeypoint", i, kHandNumKeypoints));
  if (!finite3(d_energy)) return fail(notFinite("addKeypoint", i));
  // ∂E/∂δ += Jᵀ ∂E/∂p, J the keypoint's 3×26 Jacobian (the scene has them: it was prepared for
  // a gradient).
  const Eigen::Matrix<double, kHandNumDofs, 1> d =
      scene_->hand().keypointJacobian(i).transpose() * (weight_ * d_energy);
  double* params = out_->params();
  for (int c = 0; c < kHandNumDofs; ++c) params[c] += d[c];
  return Status();
}

Status PoseTermGradient::addHandGaussian(int g, const Eigen::Vector3d& d_energy) {
  if (g < 0 || g >= kHandNumGaussians) {
    return fail(outOfRange("addHandGaussian", g, kHandNumGaussians));
  }
  if (!finite3(d_energy)) return fail(notFinite("addHandGaussian", g));
  double* m = out_->handMean(g);
  for (int k = 0; k < 3; ++k) m[k] += weight_ * d_energy[k];
  return Status();
}

Status PoseTermGradient::addObjectGaussian(int g, const Eigen::Vector3d& d_energy) {
  if (g < 0 || g >= scene_->objectCount()) {
    return fail(outOfRange("addObjectGaussian", g, scene_->objectCount()));
  }
  if (!finite3(d_energy)) return fail(notFinite("addObjectGaussian", g));
  double* m = out_->objectMean(g);
  for (int k = 0; k < 3; ++k) m[k] += weight_ * d_energy[k];
  return Status();
}

Status PoseTermGradient::addObjectPoint(const Eigen::Vector3d& point,
                                        const Eigen::Vector3d& d_energy) {
  if (!finite3(point)) return fail(invalidArgument("addObjectPoint: the point is not finite"));
  if (!finite3(d_energy)) {
    return fail(invalidArgument("addObjectPoint: the derivative is not finite"));
  }
  // ∂p/∂δ = [I | −[p − t]×] (object_model.h incrementJacobian), so ∂E/∂t = g and ∂E/∂ω =
  // (p − t) × g. Defined with or without an object model: the object pose is always a parameter.
  const Eigen::Vector3d g = weight_ * d_energy;
  const Eigen::Vector3d w = (point - scene_->pose().object.translation).cross(g);
  double* params = out_->params() + kSceneObjectOffset;
  for (int k = 0; k < 3; ++k) {
    params[k] += g[k];
    params[3 + k] += w[k];
  }
  return Status();
}

// ---- PoseTerm ----

PoseTerm::PoseTerm() = default;

double PoseTerm::accumulate(const internal::PosedScene& scene, double weight,
                            internal::SceneGradient* gradient) {
  const PoseTermView view(&scene);
  double e = 0;
  Status problem;
  if (gradient != nullptr) {
    PoseTermGradient sink(&scene, gradient, weight);
    e = energy(view, &sink);
    problem = sink.status();
  } else {
    e = energy(view, nullptr);
  }
  if (problem.ok() && !std::isfinite(e)) {
    problem = invalidArgument("the value is not finite (" + std::to_string(e) + ")");
  }
  if (problem.ok()) {
    if (!last_status_.ok()) last_status_ = Status();
    return e;
  }
  last_status_ = problem.withContext(std::string("pose term '") + name() + "'");
  // NaN everywhere: whoever reads the sum (the optimiser, checkGradient) stops on it.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (gradient != nullptr) {
    for (int k = 0; k < kSceneNumParams; ++k) gradient->params()[k] = nan;
  }
  return nan;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

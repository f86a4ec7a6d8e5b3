// The optimiser's options, its factory, and what both kinds share: the parameter metric and the
// checked evaluations.
#include "hotrack/optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/option_check.h"
#include "optim/optim_common.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

using internal::fieldError;

const char* optimizerKindName(OptimizerKind kind) {
  switch (kind) {
    case OptimizerKind::kGradientDescent: return "gradient_descent";
    case OptimizerKind::kLbfgs: return "lbfgs";
  }
  return "unknown";
}

const char* parameterScalingName(ParameterScaling scaling) {
  switch (scaling) {
    case ParameterScaling::kModel: return "model";
    case ParameterScaling::kLevers: return "levers";
  }
  return "unknown";
}

OptimizerOptions OptimizerOptions::paper() {
  OptimizerOptions o;
  o.kind = OptimizerKind::kGradientDescent;
  return o;
}

Status OptimizerOptions::validate() const {
  if (kind != OptimizerKind::kGradientDescent && kind != OptimizerKind::kLbfgs) {
    return invalidArgument("optimizer.kind = " + std::to_string(static_cast<int>(kind)) +
                           ": must be gradient_descent or lbfgs");
  }
  if (scaling != ParameterScaling::kModel && scaling != ParameterScaling::kLevers) {
    return invalidArgument("optimizer.scaling = " + std::to_string(static_cast<int>(scaling)) +
                           ": must be model or levers");
  }
  if (iterations < 1 || iterations > 100000) {
    return fieldError("optimizer.iterations", iterations, "must be 1 to 100000");
  }
  // Written as !(in range) so that NaN fails every test.
  if (!(max_step_mm > 0 && max_step_mm <= 1000)) {
    return fieldError("optimizer.max_step_mm", max_step_mm, "must be in (0, 1000]");
  }
  if (!(initial_step_mm > 0 && initial_step_mm <= max_step_mm)) {
    return fieldError(
        "optimizer.initial_step_mm", initial_step_mm,
        ("must be in (0, max_step_mm = " + std::to_string(max_step_mm) + "]").c_str());
  }
  if (!(min_step_mm >= 0 && min_step_mm <= initial_step_mm)) {
    return fieldError(
        "optimizer.min_step_mm", min_step_mm,
        ("must be in [0, initial_step_mm = " + std::to_string(initial_step_mm) + "]").c_str());
  }
  if (!(grow_factor >= 1 && grow_factor <= 10)) {
    return fieldError("optimizer.grow_factor", grow_factor, "must be in [1, 10]");
  }
  if (!(shrink_factor > 0 && shrink_factor < 1)) {
    return fieldError("optimizer.shrink_factor", shrink_factor, "must be in (0, 1)");
  }
  if (lbfgs_memory < 1 || lbfgs_memory > 64) {
    return fieldError("optimizer.lbfgs_memory", lbfgs_memory, "must be 1 to 64");
  }
  if (!(armijo_c1 > 0 && armijo_c1 < 0.5)) {
    return fieldError("optimizer.armijo_c1", armijo_c1, "must be in (0, 0.5)");
  }
  const std::pair<const char*, double> levers[] = {
      {"optimizer.hand_rotation_lever_mm", hand_rotation_lever_mm},
      {"optimizer.joint_angle_lever_mm", joint_angle_lever_mm},
      {"optimizer.object_rotation_lever_mm", object_rotation_lever_mm}};
  for (const auto& [name, value] : levers) {
    if (!(value >= 1 && value <= 1000)) {
      return fieldError(name, value, "must be in [1, 1000]");
    }
  }
  return Status();
}

Optimizer::~Optimizer() = default;

Expected<std::unique_ptr<Optimizer>> Optimizer::create(const OptimizerOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (options.kind == OptimizerKind::kLbfgs) return internal::makeLbfgs(options);
  return internal::makeGradientDescent(options);
}

}  // namespace HOTRACK_ABI_NAMESPACE

namespace internal {

Status ParameterMetric::compute(const OptimizerOptions& options, const EnergyInputs& inputs,
                                const ScenePose& pose, HandKinematics* scratch) {
  m_.fill(1.0);  // translations: 1 mm of motion per mm
  if (options.scaling == ParameterScaling::kLevers) {
    for (int i = 3; i < kHandNumGlobalDofs; ++i) {
      m_[std::size_t(i)] = options.hand_rotation_lever_mm * options.hand_rotation_lever_mm;
    }
    for (int i = kHandNumGlobalDofs; i < kHandNumDofs; ++i) {
      m_[std::size_t(i)] = options.joint_angle_lever_mm * options.joint_angle_lever_mm;
    }
    for (int i = kSceneObjectOffset + 3; i < kSceneNumParams; ++i) {
      m_[std::size_t(i)] = options.object_rotation_lever_mm * options.object_rotation_lever_mm;
    }
  } else {
    // m_i = the mean over a part's Gaussians of |∂μ_g/∂x_i|²: |δ|²_M is then, to first order
    // and without the cross terms, the mean squared motion of the part's Gaussians.
    if (inputs.hand_model == nullptr) {
      return invalidArgument("optimizer: energy inputs: hand_model is null");
    }
    HOTRACK_RETURN_IF_ERROR(inputs.hand_model->evaluate(pose.hand, scratch, true));
    for (int i = 3; i < kHandNumDofs; ++i) {
      double sum = 0;
      for (int g = 0; g < kHandNumGaussians; ++g) {
        sum += scratch->gaussianJacobian(g).col(i).squaredNorm();
      }
      m_[std::size_t(i)] = sum / kHandNumGaussians;
    }
    const ObjectModel* object = inputs.object_model;
    if (object != nullptr && !object->empty()) {
      // Turning about camera axis k moves the Gaussian at r = R·μ (about the object's origin)
      // by |e_k × r|² = |r|² − r_k² per rad².
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const IsotropicGaussian& g : object->localGaussians()) {
        const Eigen::Vector3d r = pose.object.rotation * g.mean;
        sum += Eigen::Vector3d::Constant(r.squaredNorm()) - r.cwiseProduct(r);
      }
      for (int k = 0; k < 3; ++k) {
        m_[std::size_t(kSceneObjectOffset + 3 + k)] = sum[k] / object->gaussianCount();
      }
    }
  }
  for (std::size_t i = 0; i < m_.size(); ++i) {
    // A floor of (1 mm per rad)²: a DOF that moves (almost) nothing, such as the rotation of
    // a one-Gaussian object at its origin, gets a bounded step instead of an infinite one.
    m_[i] = std::max(m_[i], 1.0);
    inverse_[i] = 1.0 / m_[i];
  }
  return Status();
}

double ParameterMetric::norm(const ParamVector& delta) const {
  double s = 0;
  for (std::size_t i = 0; i < delta.size(); ++i) s += m_[i] * delta[i] * delta[i];
  return std::sqrt(s);
}

void ParameterMetric::precondition(const ParamVector& g, ParamVector* out) const {
  for (std::size_t i = 0; i < g.size(); ++i) (*out)[i] = inverse_[i] * g[i];
}

double ParameterMetric::dualNorm(const ParamVector& g) const {
  double s = 0;
  for (std::size_t i = 0; i < g.size(); ++i) s += inverse_[i] * g[i] * g[i];
  return std::sqrt(s);
}

Status CheckedEnergy::evaluate(const ScenePose& pose, double* value, ParamVector* gradient) {
  ++report_.evaluations;
  const Status s = energy_.evaluate(inputs_, pose, value, gradient->data());
  if (!s.ok()) {
    return s.withContext(std::string(optimizer_) + ": evaluation " +
                         std::to_string(report_.evaluations) + " of energy '" + energy_.name() +
                         "'");
  }
  bool finite = std::isfinite(*value);
  for (double g : *gradient) finite = finite && std::isfinite(g);
  if (!finite) {
    report_.non_finite = true;
    return Status(StatusCode::kInternal,
                  std::string(optimizer_) + ": evaluation " + std::to_string(report_.evaluations) +
                      " of energy '" + energy_.name() + "' gave a value (" +
                      std::to_string(*value) +
                      ") or gradient that is not finite; stopped at the best pose so far");
  }
  return Status();
}

Status checkStartPose(const char* optimizer, const ScenePose* pose) {
  if (pose == nullptr) return invalidArgument(std::string(optimizer) + ": pose is null");
  if (!pose->finite()) {
    return invalidArgument(std::string(optimizer) +
                           ": the start pose is not finite (a NaN or infinite value)");
  }
  return Status();
}

Status finishAfterStartError(const Status& status, OptimizerReport* report,
                             OptimizerReport* report_out) {
  report->start_energy = report->final_energy = std::numeric_limits<double>::quiet_NaN();
  if (report_out) *report_out = *report;
  return status;
}

}  // namespace internal
}  // namespace hotrack

// optim/optim_common.h — what the two optimisers share: the parameter metric (optimizer.h,
// "Parameter scaling"), checked energy evaluations, and their factories.
#pragma once

#include <array>
#include <memory>

#include "hotrack/energy.h"
#include "hotrack/optimizer.h"

namespace hotrack::internal {

using ParamVector = std::array<double, kSceneNumParams>;

/// The diagonal metric M = diag(m_i) of the 32 parameters (optimizer.h, "Parameter scaling");
/// D = M⁻¹ is the preconditioner.
class ParameterMetric {
 public:
  /// The metric of options.scaling at `pose`. kModel evaluates the hand's kinematics with
  /// Jacobians into *scratch (which then no longer allocates). Error: the hand model's
  /// evaluation failed (a pose whose rotation is not a rotation).
  Status compute(const OptimizerOptions& options, const EnergyInputs& inputs, const ScenePose& pose,
                 HandKinematics* scratch);

  /// |δ|_M = sqrt(Σ m_i δ_i²): the step's point motion in mm.
  double norm(const ParamVector& delta) const;
  /// out = D·g.
  void precondition(const ParamVector& g, ParamVector* out) const;
  /// sqrt(gᵀ D g), the gradient's length in the dual metric.
  double dualNorm(const ParamVector& g) const;
  const ParamVector& weights() const { return m_; }

 private:
  ParamVector m_{};
  ParamVector inverse_{};
};

/// One minimisation's evaluations: counts them in the report, adds context to the energy's
/// errors and turns a value or gradient that is not finite into a kInternal error (setting
/// report.non_finite).
class CheckedEnergy {
 public:
  CheckedEnergy(const char* optimizer, EnergyTerm& energy, const EnergyInputs& inputs,
                OptimizerReport* report)
      : optimizer_(optimizer), energy_(energy), inputs_(inputs), report_(*report) {}
  Status evaluate(const ScenePose& pose, double* value, ParamVector* gradient);

 private:
  const char* optimizer_;
  EnergyTerm& energy_;
  const EnergyInputs& inputs_;
  OptimizerReport& report_;
};

/// The checks before a minimisation: a pose that is not null and is finite.
Status checkStartPose(const char* optimizer, const ScenePose* pose);

/// When the start's own evaluation fails: the energies in the report are NaN (there are none),
/// the pose stays as it was; copies the report out and returns `status`.
Status finishAfterStartError(const Status& status, OptimizerReport* report,
                             OptimizerReport* report_out);

std::unique_ptr<Optimizer> makeGradientDescent(const OptimizerOptions& options);
std::unique_ptr<Optimizer> makeLbfgs(const OptimizerOptions& options);

}  // namespace hotrack::internal

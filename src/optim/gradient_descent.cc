// The paper's optimiser (§6): analytic gradient descent with an adaptive step length [30].
//
// Each iteration tries x ⊕ (−h·D·g / |g|_D), a step of exactly h mm of point motion along the
// preconditioned gradient (optimizer.h). The step length h, not a factor on g, is what adapts:
// the energies' gradients span orders of magnitude (E_a is in mm³, larger with more data), so a
// fixed factor on g that suits one frame overshoots or crawls on the next, while a length in mm
// has one sensible scale. A trial that lowers the energy becomes the current pose and h grows
// (grow_factor, up to max_step_mm); one that does not is dropped and h shrinks (shrink_factor).
// The energy and gradient are evaluated together at every trial, so an accepted trial already
// has the gradient of the next step: one evaluation per iteration.
#include <algorithm>
#include <cmath>
#include <memory>

#include "hotrack/optimizer.h"
#include "optim/optim_common.h"

namespace hotrack::internal {
namespace {

class GradientDescent final : public Optimizer {
 public:
  explicit GradientDescent(const OptimizerOptions& options) : Optimizer(options) {}

  Status minimize(EnergyTerm& energy, const EnergyInputs& inputs, ScenePose* pose,
                  OptimizerReport* report_out) override {
    constexpr const char* kName = "optimizer (gradient_descent)";
    OptimizerReport report;
    const Status start = checkStartPose(kName, pose);
    if (!start.ok()) {
      if (report_out) *report_out = report;
      return start;
    }
    const OptimizerOptions& o = options();
    CheckedEnergy checked(kName, energy, inputs, &report);

    ScenePose current = *pose;
    double e = 0;
    ParamVector g{}, dir{}, delta{}, g_trial{};
    Status status = checked.evaluate(current, &e, &g);
    if (status.ok()) status = metric_.compute(o, inputs, current, &kinematics_);
    if (!status.ok()) return finishAfterStartError(status, &report, report_out);
    report.start_energy = e;
    const ParameterMetric& metric = metric_;
    double step = o.initial_step_mm;
    while (status.ok() && report.iterations < o.iterations) {
      metric.precondition(g, &dir);
      const double length = metric.dualNorm(g);  // |D·g|_M = sqrt(gᵀ D g)
      if (length == 0) {
        report.converged = true;  // a stationary point: no direction lowers the energy
        break;
      }
      for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = -step / length * dir[i];
      if (o.block_steps) {
        // Each block's length in the metric: sqrt(Σ g_i dir_i) over its parameters.
        double block[2] = {0, 0};
        for (std::size_t i = 0; i < delta.size(); ++i)
          block[i < std::size_t(kHandNumDofs) ? 0 : 1] += g[i] * dir[i];
        for (std::size_t i = 0; i < delta.size(); ++i) {
          const double b = block[i < std::size_t(kHandNumDofs) ? 0 : 1];
          delta[i] = b > 0 ? -step / std::sqrt(b) * dir[i] : 0.0;
        }
      }
      ScenePose trial = current;
      status = trial.applyIncrement(delta.data());
      if (!status.ok()) break;
      ++report.iterations;
      double e_trial = 0;
      status = checked.evaluate(trial, &e_trial, &g_trial);
      if (!status.ok()) break;
      if (e_trial < e) {
        current = trial;
        e = e_trial;
        g = g_trial;
        ++report.accepted_steps;
        step = std::min(step * o.grow_factor, o.max_step_mm);
      } else {
        step *= o.shrink_factor;
        if (step < o.min_step_mm) {
          report.converged = true;
          break;
        }
      }
    }
    *pose = current;  // the best pose evaluated (the start when nothing was better)
    report.final_energy = e;
    report.final_step_mm = step;
    if (report_out) *report_out = report;
    return status;
  }

 private:
  ParameterMetric metric_;
  HandKinematics kinematics_;  // the metric's scratch: allocates on the first call only
};

}  // namespace

std::unique_ptr<Optimizer> makeGradientDescent(const OptimizerOptions& options) {
  return std::make_unique<GradientDescent>(options);
}

}  // namespace hotrack::internal

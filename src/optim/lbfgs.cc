// L-BFGS (Nocedal & Wright, Numerical Optimization, 2nd ed., Alg. 7.4 and 7.5) in the
// parameter metric of optimizer.h, with an Armijo backtracking line search.
//
// The metric enters as the initial inverse Hessian H₀ = γ·D (D = M⁻¹): the recursion is then
// plain L-BFGS in the scaled coordinates M^½·δ, where the parameters have comparable units.
// γ = sᵀy / (yᵀ D y) of the newest pair sets the step's scale from the measured curvature, so
// the full step t = 1 is usually accepted. Increments are local (δ at the current pose), and s,
// y pair an increment with the change of the gradient along it; the rotation increments are
// about the fixed camera axes, so gradients at nearby poses are in the same coordinates and no
// transport is needed.
//
// Before the first curvature pair (and after a reset) the direction is −D·g scaled to the
// current steepest-descent length, which adapts as in gradient descent: it starts at
// initial_step_mm and grows after a full step that was accepted, so the first iterations are
// no worse than the paper's. Every trial is one evaluation with its gradient, so an accepted
// trial has the gradient of the next iteration. Pairs with too little curvature (sᵀy <= 0:
// a non-convex stretch; Armijo alone does not guarantee sᵀy > 0) are skipped, which keeps H
// positive definite. A direction that is not one of descent, or a line search that shrinks
// below min_step_mm, resets the history and falls back to steepest descent once.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "hotrack/optimizer.h"
#include "optim/optim_common.h"

namespace hotrack::internal {
namespace {

double dot(const ParamVector& a, const ParamVector& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

class Lbfgs final : public Optimizer {
 public:
  explicit Lbfgs(const OptimizerOptions& options)
      : Optimizer(options),
        s_(std::size_t(options.lbfgs_memory)),
        y_(std::size_t(options.lbfgs_memory)),
        rho_(std::size_t(options.lbfgs_memory)),
        alpha_(std::size_t(options.lbfgs_memory)) {}

  Status minimize(EnergyTerm& energy, const EnergyInputs& inputs, ScenePose* pose,
                  OptimizerReport* report_out) override {
    constexpr const char* kName = "optimizer (lbfgs)";
    OptimizerReport report;
    const Status start = checkStartPose(kName, pose);
    if (!start.ok()) {
      if (report_out) *report_out = report;
      return start;
    }
    const OptimizerOptions& o = options();
    CheckedEnergy checked(kName, energy, inputs, &report);
    count_ = 0;
    newest_ = -1;

    ScenePose current = *pose;
    double e = 0;
    ParamVector g{}, d{}, delta{}, g_trial{};
    Status status = checked.evaluate(current, &e, &g);
    if (status.ok()) status = metric_.compute(o, inputs, current, &kinematics_);
    if (!status.ok()) return finishAfterStartError(status, &report, report_out);
    report.start_energy = e;
    const ParameterMetric& metric = metric_;

    double steepest_step = o.initial_step_mm;  // the length of a steepest-descent direction
    double last_step = 0;
    while (status.ok() && report.iterations < o.iterations) {
      // The direction d and its length in mm.
      bool steepest = count_ == 0 || !direction(metric, g, &d);
      if (steepest) {
        count_ = 0;
        const double gnorm = metric.dualNorm(g);
        if (gnorm == 0) {
          report.converged = true;
          break;
        }
        metric.precondition(g, &d);
        for (double& v : d) v *= -steepest_step / gnorm;
      }
      double length = metric.norm(d);
      if (length > o.max_step_mm) {
        for (double& v : d) v *= o.max_step_mm / length;
        length = o.max_step_mm;
      }
      const double slope = dot(g, d);  // < 0 for a descent direction

      // Backtracking: t = 1, shrink_factor, shrink_factor², … until Armijo holds.
      double t = 1.0;
      bool accepted = false, exhausted = false;
      while (report.iterations < o.iterations) {
        for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = t * d[i];
        ScenePose trial = current;
        status = trial.applyIncrement(delta.data());
        if (!status.ok()) break;
        ++report.iterations;
        last_step = t * length;
        double e_trial = 0;
        status = checked.evaluate(trial, &e_trial, &g_trial);
        if (!status.ok()) break;
        if (e_trial < e && e_trial <= e + o.armijo_c1 * t * slope) {
          pushPair(metric, delta, g_trial, g);
          current = trial;
          e = e_trial;
          g = g_trial;
          ++report.accepted_steps;
          accepted = true;
          if (steepest) {
            steepest_step =
                t == 1.0 ? std::min(steepest_step * o.grow_factor, o.max_step_mm) : t * length;
          }
          break;
        }
        t *= o.shrink_factor;
        if (t * length < o.min_step_mm) {
          exhausted = true;
          break;
        }
      }
      if (!status.ok() || accepted) continue;
      if (!exhausted) break;  // out of budget inside the line search
      if (steepest) {
        report.converged = true;  // not even a tiny steepest step lowers the energy
        break;
      }
      count_ = 0;  // the quasi-Newton direction failed: one steepest-descent try
      steepest_step = std::max(o.min_step_mm, std::min(o.initial_step_mm, length));
    }
    *pose = current;  // the best pose evaluated (the start when nothing was better)
    report.final_energy = e;
    report.final_step_mm = last_step;
    if (report_out) *report_out = report;
    return status;
  }

 private:
  // Stores the pair (s, y) = (step, g_new − g_old) unless its curvature is too small.
  void pushPair(const ParameterMetric& metric, const ParamVector& s, const ParamVector& g_new,
                const ParamVector& g_old) {
    ParamVector y;
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = g_new[i] - g_old[i];
    const double sy = dot(s, y);
    // sᵀy against |s|_M·|y|_D, the largest it could be: a relative test, free of the energy's
    // scale.
    if (!(sy > 1e-10 * metric.norm(s) * metric.dualNorm(y))) return;
    const int memory = static_cast<int>(s_.size());
    newest_ = (newest_ + 1) % memory;
    s_[std::size_t(newest_)] = s;
    y_[std::size_t(newest_)] = y;
    rho_[std::size_t(newest_)] = 1.0 / sy;
    count_ = std::min(count_ + 1, memory);
  }

  // The two-loop recursion: d = −H·g. False when d is not a descent direction.
  bool direction(const ParameterMetric& metric, const ParamVector& g, ParamVector* d) {
    const int memory = static_cast<int>(s_.size());
    ParamVector q = g;
    for (int k = 0; k < count_; ++k) {  // newest to oldest
      const std::size_t i = std::size_t((newest_ - k + memory) % memory);
      alpha_[i] = rho_[i] * dot(s_[i], q);
      for (std::size_t j = 0; j < q.size(); ++j) q[j] -= alpha_[i] * y_[i][j];
    }
    const std::size_t n = std::size_t(newest_);
    ParamVector dy;
    metric.precondition(y_[n], &dy);
    const double gamma = 1.0 / (rho_[n] * dot(y_[n], dy));  // sᵀy / (yᵀ D y)
    ParamVector r;
    metric.precondition(q, &r);
    for (double& v : r) v *= gamma;
    for (int k = count_ - 1; k >= 0; --k) {  // oldest to newest
      const std::size_t i = std::size_t((newest_ - k + memory) % memory);
      const double beta = rho_[i] * dot(y_[i], r);
      for (std::size_t j = 0; j < r.size(); ++j) r[j] += s_[i][j] * (alpha_[i] - beta);
    }
    bool finite = true;
    for (std::size_t j = 0; j < r.size(); ++j) {
      (*d)[j] = -r[j];
      finite = finite && std::isfinite(r[j]);
    }
    return finite && dot(g, *d) < 0;
  }

  // The history, a ring of lbfgs_memory pairs allocated once: newest_ is the last written.
  std::vector<ParamVector> s_, y_;
  std::vector<double> rho_, alpha_;
  int count_ = 0;
  int newest_ = -1;
  ParameterMetric metric_;
  HandKinematics kinematics_;  // the metric's scratch: allocates on the first call only
};

}  // namespace

std::unique_ptr<Optimizer> makeLbfgs(const OptimizerOptions& options) {
  return std::make_unique<Lbfgs>(options);
}

}  // namespace hotrack::internal

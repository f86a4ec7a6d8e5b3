// hotrack/optimizer.h — minimising one energy (energy.h) from a start pose: the paper's
// analytic gradient descent with an adaptive step length (Sridhar et al., ECCV 2016, §6: "10
// iterations per proposal, adaptive step length" [30]), and L-BFGS behind the same interface.
//
// The tracker runs one optimiser per proposal (E_align, E_label), each from the last frame's
// pose; this class only minimises one EnergyTerm from the pose it is given.
//
// Parameter scaling. The 32 parameters have different units and lever arms: a translation
// moves every Gaussian of its part by the same millimetres; a rotation of 1 rad moves a Gaussian
// at distance ℓ from the pivot by ℓ mm (the hand turns about the wrist, its Gaussians 0–185 mm
// away; a finger joint moves only the few Gaussians beyond it, by 10–90 mm; the object turns
// about its centre). A plain gradient step would turn the hand far too little and the finger
// tips far too much. Both optimisers therefore work in a diagonal metric
//   |δ|²_M = Σ m_i δ_i²,   m_i = 1 for translations (mm), mm² per rad² for rotations and angles,
// in which |δ|_M is roughly the motion of the model's Gaussians in mm, and step along the
// preconditioned gradient −D·g, D = M⁻¹: the steepest descent direction in that metric (a
// Jacobi preconditioner when M approximates the diagonal of the Hessian). Step lengths and
// limits are in mm of that motion, so the options do not depend on the energy's scale (E_a is
// in mm³ and grows with the number of data Gaussians). Two metrics (ParameterScaling):
//   kModel   m_i = the mean over the part's Gaussians of |∂μ_g/∂x_i|², from the kinematics at
//            the start pose: |δ|_M is then the RMS motion of the part's Gaussians (to first
//            order, without cross terms), and each DOF is scaled by what it really moves. For
//            the default hand, per rad²: a DIP joint (one or two Gaussians) m ≈ 5–10 mm², an
//            MCP flexion ≈ 400 mm², a global rotation 3000–10000 mm². The default: on rendered
//            frames, gradient descent gets closer with it in 10 evaluations than with kLevers
//            in 40 (benchmarks/optimizer_bench.cc).
//   kLevers  m_i = ℓ² with one fixed lever ℓ per group (hand rotation, joint angles, object
//            rotation), the options below.
//
// Budget. `iterations` counts energy evaluations after the start, each with its gradient, for
// both kinds, so equal budgets cost about the same time: a gradient-descent step that is
// rejected and an L-BFGS line-search trial each use one. A call evaluates the start once more.
//
// Guarantees. The pose returned is the lowest-energy pose evaluated: never worse than the
// start, and always finite. No heap allocation per call once the energy has seen its largest
// inputs (the L-BFGS history is allocated by create()).
//
// Threads: one Optimizer must not run two minimisations at once (L-BFGS keeps its history in
// the object); give each thread its own, as with the energies.
#pragma once

#include <memory>

#include "hotrack/energy.h"
#include "hotrack/export.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

enum class OptimizerKind {
  /// The paper's: steps along −D·g; a step that lowers the energy is kept and the step length
  /// grows, one that does not is undone and the length shrinks (adaptive step length, [30]).
  kGradientDescent,
  /// Limited-memory BFGS (two-loop recursion, initial inverse Hessian γ·D) with an Armijo
  /// backtracking line search; not in the paper. Uses the curvature the gradients reveal, so
  /// it converges in fewer evaluations on the smooth alignment energies.
  kLbfgs,
};

/// "gradient_descent" or "lbfgs".
HOTRACK_EXPORT const char* optimizerKindName(OptimizerKind kind);

/// The metric of the parameters (see "Parameter scaling" above).
enum class ParameterScaling {
  kModel,   ///< from the model's Jacobians at the start pose (default)
  kLevers,  ///< fixed levers: hand_rotation_lever_mm, joint_angle_lever_mm, object_rotation_…
};

/// "model" or "levers".
HOTRACK_EXPORT const char* parameterScalingName(ParameterScaling scaling);

struct HOTRACK_EXPORT OptimizerOptions {
  /// Default L-BFGS (the paper's: gradient descent, TrackerOptions::paper()): within the same
  /// budget it comes within 2 mm of the true labels' error with the forests' (docs/defaults.md).
  OptimizerKind kind = OptimizerKind::kLbfgs;
  /// Energy-and-gradient evaluations after the start's (see "Budget" above); 1 to 100000,
  /// default 10 (§6: 10 iterations per proposal).
  int iterations = 10;
  /// The length of the first step (gradient descent, and L-BFGS before it has curvature
  /// pairs), mm of point motion (|δ|_M); (0, max_step_mm], default 4: of the order of the
  /// frame-to-frame motion at 30 fps, so the first trial is rarely wasted.
  double initial_step_mm = 4.0;
  /// Gradient descent (and L-BFGS's steepest-descent steps, before it has curvature pairs):
  /// the step length is multiplied by this after a step that lowered the energy; [1, 10],
  /// default 1.5.
  double grow_factor = 1.5;
  /// Gradient descent: the step length is multiplied by this after a step that did not;
  /// L-BFGS: the line search's backtracking factor. (0, 1), default 0.5.
  double shrink_factor = 0.5;
  /// No step moves the model by more than this, mm of point motion (|δ|_M); (0, 1000],
  /// default 20. Keeps one step within the reach of the gradient it was taken along: a few
  /// sigmas of the hand's Gaussians (6.5–13 mm in the default model).
  double max_step_mm = 20.0;
  /// The optimisation stops early when the step length falls below this (converged to the
  /// energy's precision), mm of point motion; [0, initial_step_mm], default 0.01; 0 never stops
  /// early.
  double min_step_mm = 0.01;
  /// Gradient descent: the hand's and the object's parts of each step are each h mm long
  /// (true), rather than h mm for the whole 32-vector (false, the paper's plain descent). The
  /// two are nearly independent (only E_c couples them) but their gradients can differ by
  /// orders of magnitude. Default false: it measured worse (docs/defaults.md).
  bool block_steps = false;
  /// L-BFGS: curvature pairs kept; 1 to 64, default 5.
  int lbfgs_memory = 5;
  /// L-BFGS: the Armijo constant c₁ of the sufficient-decrease test E(x + t·d) <= E(x) +
  /// c₁·t·gᵀd; (0, 0.5), default 1e-4 (the usual value: nearly any decrease is accepted).
  double armijo_c1 = 1e-4;
  /// The parameter metric (see "Parameter scaling" above); default kModel.
  ParameterScaling scaling = ParameterScaling::kModel;
  /// kLevers only: ℓ of the hand's global rotation (DOFs 3–5), mm per rad; [1, 1000], default
  /// 80, about the RMS distance of the hand's Gaussians from the wrist.
  double hand_rotation_lever_mm = 80.0;
  /// kLevers only: ℓ of the 20 joint angles, mm per rad; [1, 1000], default 40, a typical
  /// length of finger beyond a joint (about 20 mm beyond a DIP, 90 mm beyond an MCP).
  double joint_angle_lever_mm = 40.0;
  /// kLevers only: ℓ of the object's rotation (object DOFs 3–5), mm per rad; [1, 1000],
  /// default 50, the RMS radius of a hand-held object (a 60×80×120 mm box: 45 mm).
  double object_rotation_lever_mm = 50.0;

  /// ok, or an error naming the field ("optimizer.iterations = 0: must be 1 to 100000").
  Status validate() const;
  /// The paper's optimiser: gradient descent, the rest as the defaults.
  static OptimizerOptions paper();
};

/// What one minimisation did.
struct OptimizerReport {
  int iterations = 0;      ///< trial poses evaluated after the start (<= options.iterations)
  int evaluations = 0;     ///< all energy evaluations, the start's included
  int accepted_steps = 0;  ///< trials that became the current pose
  /// The energy at the start, and at the returned pose (the lowest evaluated, <= start);
  /// both NaN when the start's own evaluation failed.
  double start_energy = 0;
  double final_energy = 0;
  /// The last step length tried, mm of point motion.
  double final_step_mm = 0;
  /// True when it stopped because the step fell below min_step_mm (or the gradient was 0).
  bool converged = false;
  /// True when an evaluation gave a value or gradient that is not finite (minimize then
  /// returns an error and the best pose before it).
  bool non_finite = false;
};

/// Minimises an energy from a start pose. Create with create(); not copyable.
class HOTRACK_EXPORT Optimizer {
 public:
  /// A gradient-descent or L-BFGS optimiser (options.kind). Error: invalid options.
  static Expected<std::unique_ptr<Optimizer>> create(const OptimizerOptions& options = {});

  virtual ~Optimizer();
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;

  const OptimizerOptions& options() const { return options_; }

  /// Minimises `energy` over the 32 parameters from *pose, writing the best pose found back
  /// into *pose and, when report is not null, what happened into *report.
  /// Errors: a null pose, a start pose that is not finite (pose untouched); an error of the
  /// energy's evaluate, returned as it is (with context); a value or gradient that is not
  /// finite (kInternal, report->non_finite). After an error mid-way *pose holds the best pose
  /// evaluated before it (the start when the start's evaluation failed), never a worse one.
  virtual Status minimize(EnergyTerm& energy, const EnergyInputs& inputs, ScenePose* pose,
                          OptimizerReport* report) = 0;

 protected:
  explicit Optimizer(const OptimizerOptions& options) : options_(options) {}

 private:
  OptimizerOptions options_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

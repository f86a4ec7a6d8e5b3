// The optimiser on energies whose minimum is known (the temporal prior E_t with X_{t−1} =
// X_{t−2} = P has its minimum at P), its options, and its error paths: a start pose that is not
// finite, an energy that fails at the start or mid-way, an energy that turns NaN mid-way.
#include <gtest/gtest.h>
#include <hotrack/energy.h>
#include <hotrack/optimizer.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "energy/posed_scene.h"
#include "energy/terms.h"
#include "support/rendered_scene.h"

namespace {

using namespace hotrack;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Optimizer& make(std::unique_ptr<Optimizer>* holder, OptimizerKind kind, int iterations) {
  OptimizerOptions o;
  o.kind = kind;
  o.iterations = iterations;
  auto created = Optimizer::create(o);
  EXPECT_TRUE(created.ok()) << created.status().toString();
  *holder = std::move(created).value();
  return **holder;
}

// A pose some way from `p` in every parameter.
ScenePose awayFrom(const ScenePose& p) { return internal::perturbedStart(p, 7, {15.0, 0.3, 0.3}); }

// The distance of hand pose `a` from `b`: translation (mm), rotation and largest joint-angle
// error (rad). (Without an object model the energies leave the object out.)
struct PoseDistance {
  double translation_mm = 0, rotation_rad = 0, angle_rad = 0;
};
PoseDistance distance(const ScenePose& a, const ScenePose& b) {
  PoseDistance d;
  d.translation_mm = (a.hand.translation - b.hand.translation).norm();
  RigidPose ha, hb;
  ha.rotation = a.hand.rotation;
  hb.rotation = b.hand.rotation;
  d.rotation_rad = rotationDistance(ha, hb);
  for (int i = 0; i < kHandNumAngles; ++i) {
    d.angle_rad = std::max(d.angle_rad,
                           std::abs(a.hand.angles[std::size_t(i)] - b.hand.angles[std::size_t(i)]));
  }
  return d;
}

struct TemporalCase {
  HandModel model;
  ScenePose target = internal::renderedSceneTruth();
  EnergyInputs inputs;
  TemporalCase() {
    inputs.hand_model = &model;
    inputs.previous = target;
    inputs.before_previous = target;
  }
};

// E_t's Hessian is 2·I in mm and rad, so the metric with every lever 1 mm is its natural one:
// there both kinds must converge quickly.
OptimizerOptions identityMetric(OptimizerKind kind, int iterations) {
  OptimizerOptions o;
  o.kind = kind;
  o.iterations = iterations;
  o.scaling = ParameterScaling::kLevers;
  o.hand_rotation_lever_mm = o.joint_angle_lever_mm = o.object_rotation_lever_mm = 1.0;
  o.min_step_mm = 0;
  return o;
}

struct TemporalRun {
  OptimizerReport report;
  PoseDistance before, after;
};

TemporalRun minimizeTemporal(const OptimizerOptions& options) {
  TemporalCase c;
  TemporalTerm term;
  auto opt = Optimizer::create(options);
  EXPECT_TRUE(opt.ok()) << opt.status().toString();
  ScenePose pose = awayFrom(c.target);
  TemporalRun run;
  run.before = distance(pose, c.target);
  const Status s = (*opt)->minimize(term, c.inputs, &pose, &run.report);
  EXPECT_TRUE(s.ok()) << s.toString();
  run.after = distance(pose, c.target);
  std::printf(
      "temporal, %s, %s metric: E %.4g -> %.3g in %d evaluations (%d accepted); "
      "hand translation %.1f -> %.2g mm, rotation %.2f -> %.2g rad, angles %.2f -> "
      "%.2g rad\n",
      optimizerKindName(options.kind),
      options.scaling == ParameterScaling::kModel ? "model" : "identity", run.report.start_energy,
      run.report.final_energy, run.report.evaluations, run.report.accepted_steps,
      run.before.translation_mm, run.after.translation_mm, run.before.rotation_rad,
      run.after.rotation_rad, run.before.angle_rad, run.after.angle_rad);
  return run;
}

TEST(Optimizer, BothKindsFindTheMinimumOfTheTemporalPrior) {
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    const TemporalRun run = minimizeTemporal(identityMetric(kind, 60));
    EXPECT_LT(run.after.translation_mm, 1e-3) << optimizerKindName(kind);
    EXPECT_LT(run.after.rotation_rad, 1e-4);
    EXPECT_LT(run.after.angle_rad, 1e-4);
    EXPECT_LT(run.report.final_energy, 1e-8 * run.report.start_energy);
  }
}

TEST(Optimizer, LbfgsLearnsTheCurvatureTheMetricMisses) {
  // The default metric is made for E_a: it weighs a hand rotation ~10⁴ times a translation,
  // which suits point motion but not E_t (rad² weighed like mm²). Gradient descent then crawls
  // along the rotations; L-BFGS measures the curvature and gets there anyway.
  OptimizerOptions o;
  o.iterations = 300;
  o.kind = OptimizerKind::kGradientDescent;
  const TemporalRun gd = minimizeTemporal(o);
  o.kind = OptimizerKind::kLbfgs;
  const TemporalRun lbfgs = minimizeTemporal(o);
  EXPECT_LT(lbfgs.after.translation_mm, 1e-3);
  EXPECT_LT(lbfgs.after.rotation_rad, 1e-3);
  EXPECT_LT(lbfgs.after.angle_rad, 1e-3);
  EXPECT_LT(lbfgs.report.final_energy, 1e-3 * gd.report.final_energy);
  EXPECT_LT(gd.report.final_energy, 1e-2 * gd.report.start_energy);
}

TEST(Optimizer, JointLimitsPullAnglesBackIntoTheirRange) {
  // E_p is zero inside the limits: from angles beyond them, both kinds reach E_p ≈ 0.
  TemporalCase c;
  JointLimitTerm term;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    std::unique_ptr<Optimizer> holder;
    Optimizer& opt = make(&holder, kind, 100);
    ScenePose pose = c.target;
    for (int i = 0; i < kHandNumAngles; ++i) {
      pose.hand.angles[std::size_t(i)] = c.model.limit(i).upper + 0.3;
    }
    OptimizerReport report;
    ASSERT_TRUE(opt.minimize(term, c.inputs, &pose, &report).ok());
    std::printf("joint limits, %s: E_p %.3g -> %.3g rad² in %d evaluations\n",
                optimizerKindName(kind), report.start_energy, report.final_energy,
                report.evaluations);
    EXPECT_LT(report.final_energy, 1e-4 * report.start_energy) << optimizerKindName(kind);
  }
}

TEST(Optimizer, ReportCountsEvaluations) {
  TemporalCase c;
  TemporalTerm term;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    std::unique_ptr<Optimizer> holder;
    Optimizer& opt = make(&holder, kind, 10);
    ScenePose pose = awayFrom(c.target);
    OptimizerReport report;
    ASSERT_TRUE(opt.minimize(term, c.inputs, &pose, &report).ok());
    EXPECT_EQ(report.iterations, 10) << optimizerKindName(kind);  // far from converged
    EXPECT_EQ(report.evaluations, 11);
    EXPECT_GE(report.accepted_steps, 1);
    EXPECT_LE(report.accepted_steps, report.iterations);
    EXPECT_LT(report.final_energy, report.start_energy);
    EXPECT_FALSE(report.converged);
    EXPECT_FALSE(report.non_finite);
    double e = 0;
    ASSERT_TRUE(term.evaluate(c.inputs, pose, &e, nullptr).ok());
    EXPECT_EQ(e, report.final_energy);  // the report's energy is the returned pose's
  }
}

TEST(Optimizer, AtTheMinimumItStopsAndKeepsThePose) {
  TemporalCase c;
  TemporalTerm term;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    std::unique_ptr<Optimizer> holder;
    Optimizer& opt = make(&holder, kind, 50);
    ScenePose pose = c.target;
    OptimizerReport report;
    ASSERT_TRUE(opt.minimize(term, c.inputs, &pose, &report).ok());
    EXPECT_TRUE(report.converged) << optimizerKindName(kind);
    EXPECT_LT(report.evaluations, 51);
    EXPECT_LE(report.final_energy, report.start_energy);
    EXPECT_LT(distance(pose, c.target).translation_mm, 1e-6);
  }
}

TEST(Optimizer, OptionsNameTheField) {
  EXPECT_TRUE(OptimizerOptions().validate().ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*breakIt)(OptimizerOptions*, double);
    double value;
    const char* message;
  };
  const Case cases[] = {
      {[](OptimizerOptions* o, double v) { o->iterations = int(v); }, 0,
       "optimizer.iterations = 0: must be 1 to 100000"},
      {[](OptimizerOptions* o, double v) { o->iterations = int(v); }, 100001,
       "optimizer.iterations = 100001"},
      {[](OptimizerOptions* o, double v) { o->initial_step_mm = v; }, 0,
       "optimizer.initial_step_mm = 0"},
      {[](OptimizerOptions* o, double v) { o->initial_step_mm = v; }, 25,
       "optimizer.initial_step_mm = 25: must be in (0, max_step_mm"},
      {[](OptimizerOptions* o, double v) { o->max_step_mm = v; }, nan, "optimizer.max_step_mm"},
      {[](OptimizerOptions* o, double v) { o->min_step_mm = v; }, -1, "optimizer.min_step_mm = -1"},
      {[](OptimizerOptions* o, double v) { o->grow_factor = v; }, 0.9,
       "optimizer.grow_factor = 0.9: must be in [1, 10]"},
      {[](OptimizerOptions* o, double v) { o->shrink_factor = v; }, 1,
       "optimizer.shrink_factor = 1: must be in (0, 1)"},
      {[](OptimizerOptions* o, double v) { o->lbfgs_memory = int(v); }, 0,
       "optimizer.lbfgs_memory = 0"},
      {[](OptimizerOptions* o, double v) { o->armijo_c1 = v; }, 0.5, "optimizer.armijo_c1 = 0.5"},
      {[](OptimizerOptions* o, double v) { o->hand_rotation_lever_mm = v; }, 0,
       "optimizer.hand_rotation_lever_mm = 0: must be in [1, 1000]"},
      {[](OptimizerOptions* o, double v) { o->joint_angle_lever_mm = v; }, nan,
       "optimizer.joint_angle_lever_mm = nan"},
      {[](OptimizerOptions* o, double v) { o->object_rotation_lever_mm = v; }, 2000,
       "optimizer.object_rotation_lever_mm = 2000"},
      {[](OptimizerOptions* o, double v) { o->kind = OptimizerKind(int(v)); }, 7,
       "optimizer.kind = 7"},
      {[](OptimizerOptions* o, double v) { o->scaling = ParameterScaling(int(v)); }, 9,
       "optimizer.scaling = 9"},
  };
  for (const Case& c : cases) {
    OptimizerOptions o;
    c.breakIt(&o, c.value);
    const Status s = o.validate();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << c.message;
    EXPECT_TRUE(has(s.message(), c.message)) << s.message();
    const auto created = Optimizer::create(o);
    EXPECT_FALSE(created.ok()) << c.message;
    EXPECT_EQ(created.status().message(), s.message());
  }
  EXPECT_STREQ(optimizerKindName(OptimizerKind::kGradientDescent), "gradient_descent");
  EXPECT_STREQ(optimizerKindName(OptimizerKind::kLbfgs), "lbfgs");
  EXPECT_STREQ(parameterScalingName(ParameterScaling::kModel), "model");
  EXPECT_STREQ(parameterScalingName(ParameterScaling::kLevers), "levers");
}

TEST(Optimizer, CreateGivesTheKindAsked) {
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    OptimizerOptions o;
    o.kind = kind;
    o.iterations = 3;
    auto created = Optimizer::create(o);
    ASSERT_TRUE(created.ok());
    EXPECT_EQ((*created)->options().kind, kind);
    EXPECT_EQ((*created)->options().iterations, 3);
  }
}

bool samePose(const ScenePose& a, const ScenePose& b) {
  // Bitwise, so that NaNs compare equal to themselves.
  return std::memcmp(&a.hand.translation, &b.hand.translation, sizeof(a.hand.translation)) == 0 &&
         std::memcmp(&a.hand.rotation, &b.hand.rotation, sizeof(a.hand.rotation)) == 0 &&
         std::memcmp(a.hand.angles.data(), b.hand.angles.data(), sizeof(a.hand.angles)) == 0 &&
         std::memcmp(&a.object.translation, &b.object.translation, sizeof(a.object.translation)) ==
             0 &&
         std::memcmp(&a.object.rotation, &b.object.rotation, sizeof(a.object.rotation)) == 0;
}

TEST(Optimizer, NonFiniteStartPoseIsAnErrorAndThePoseIsUntouched) {
  TemporalCase c;
  TemporalTerm term;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    std::unique_ptr<Optimizer> holder;
    Optimizer& opt = make(&holder, kind, 10);
    ScenePose pose = awayFrom(c.target);
    pose.hand.angles[3] = std::numeric_limits<double>::quiet_NaN();
    const ScenePose copy = pose;
    OptimizerReport report;
    report.evaluations = 99;
    const Status s = opt.minimize(term, c.inputs, &pose, &report);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(has(s.message(), "start pose is not finite")) << s.message();
    EXPECT_TRUE(samePose(pose, copy));
    EXPECT_EQ(report.evaluations, 0);
    pose.hand.angles[3] = 0;
    pose.object.translation.x() = std::numeric_limits<double>::infinity();
    EXPECT_EQ(opt.minimize(term, c.inputs, &pose, nullptr).code(), StatusCode::kInvalidArgument);
    // A null pose.
    const Status null_pose = opt.minimize(term, c.inputs, nullptr, nullptr);
    EXPECT_EQ(null_pose.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(has(null_pose.message(), "pose is null")) << null_pose.message();
  }
}

TEST(Optimizer, AnEnergyErrorAtTheStartIsReturnedWithThePoseUntouched) {
  TemporalCase c;
  c.inputs.hand_model = nullptr;  // the energy's inputs are invalid
  TemporalTerm term;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    std::unique_ptr<Optimizer> holder;
    Optimizer& opt = make(&holder, kind, 10);
    ScenePose pose = awayFrom(c.target);
    const ScenePose copy = pose;
    OptimizerReport report;
    const Status s = opt.minimize(term, c.inputs, &pose, &report);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_TRUE(has(s.message(), "hand_model is null")) << s.message();
    EXPECT_TRUE(has(s.message(), "evaluation 1 of energy 'temporal'")) << s.message();
    EXPECT_TRUE(samePose(pose, copy));
    EXPECT_EQ(report.evaluations, 1);
    EXPECT_TRUE(std::isnan(report.start_energy));
  }
}

// Wraps another term; on chosen evaluations returns NaN, or breaks the inputs so that the next
// evaluation fails (an occlusion weight set out of [0, 1]). Records every value it returns.
class FaultyEnergy final : public EnergyTerm {
 public:
  explicit FaultyEnergy(EnergyTerm* inner) : inner_(inner) {}
  const char* name() const override { return "faulty"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override {
    ++calls;
    double e = hotrack::internal::EnergyTermAccess::accumulate(*inner_, scene, weight, gradient);
    if (calls == nan_at) e = std::numeric_limits<double>::quiet_NaN();
    if (calls == break_inputs_after && weight_to_break) *weight_to_break = 2.0f;
    values.push_back(e);
    return e;
  }
  int calls = 0;
  int nan_at = -1;
  int break_inputs_after = -1;
  float* weight_to_break = nullptr;
  std::vector<double> values;

 private:
  EnergyTerm* inner_;
};

TEST(Optimizer, NaNMidwayStopsAtTheBestPoseWithAnError) {
  TemporalCase c;
  TemporalTerm inner;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    FaultyEnergy faulty(&inner);
    faulty.nan_at = 5;
    std::unique_ptr<Optimizer> holder;
    Optimizer& opt = make(&holder, kind, 10);
    ScenePose pose = awayFrom(c.target);
    OptimizerReport report;
    const Status s = opt.minimize(faulty, c.inputs, &pose, &report);
    EXPECT_EQ(s.code(), StatusCode::kInternal) << optimizerKindName(kind);
    EXPECT_TRUE(has(s.message(), "evaluation 5 of energy 'faulty'")) << s.message();
    EXPECT_TRUE(has(s.message(), "not finite")) << s.message();
    EXPECT_TRUE(report.non_finite);
    EXPECT_EQ(report.evaluations, 5);
    EXPECT_TRUE(pose.finite());
    // The best of the four finite evaluations, and below the start.
    double best = faulty.values[0];
    for (int i = 0; i < 4; ++i) best = std::min(best, faulty.values[std::size_t(i)]);
    EXPECT_EQ(report.final_energy, best);
    EXPECT_LT(report.final_energy, report.start_energy);
    double e = 0;
    ASSERT_TRUE(inner.evaluate(c.inputs, pose, &e, nullptr).ok());
    EXPECT_EQ(e, best);
  }
}

TEST(Optimizer, AnEnergyErrorMidwayIsReturnedWithTheBestPose) {
  TemporalCase c;
  std::array<float, kHandNumGaussians> occlusion;
  occlusion.fill(1.0f);
  c.inputs.occlusion_weights = occlusion.data();
  TemporalTerm inner;
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    occlusion.fill(1.0f);
    FaultyEnergy faulty(&inner);
    faulty.break_inputs_after = 3;
    faulty.weight_to_break = &occlusion[4];
    std::unique_ptr<Optimizer> holder;
    Optimizer& opt = make(&holder, kind, 10);
    ScenePose pose = awayFrom(c.target);
    OptimizerReport report;
    const Status s = opt.minimize(faulty, c.inputs, &pose, &report);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << optimizerKindName(kind);
    EXPECT_TRUE(has(s.message(), "evaluation 4 of energy 'faulty'")) << s.message();
    EXPECT_TRUE(has(s.message(), "occlusion_weights[4] = 2")) << s.message();
    EXPECT_FALSE(report.non_finite);
    ASSERT_EQ(faulty.values.size(), 3u);
    EXPECT_EQ(report.final_energy,
              std::min({faulty.values[0], faulty.values[1], faulty.values[2]}));
    EXPECT_LT(report.final_energy, report.start_energy);
    EXPECT_TRUE(pose.finite());
  }
}

}  // namespace

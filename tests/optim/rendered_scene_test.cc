// The optimiser on the real energies of a rendered hand-and-box frame (support/rendered_scene.h):
// from the true pose perturbed (10 mm and 0.1 rad for the hand and the box, ±0.2 rad on every
// joint angle), E_align goes down in 10 iterations, the pose gets near the truth in 100, and
// L-BFGS gets lower than gradient descent for the same number of evaluations.
#include "support/rendered_scene.h"

#include <gtest/gtest.h>
#include <hotrack/energy.h>
#include <hotrack/optimizer.h>

#include <memory>
#include <vector>

namespace {

using namespace hotrack;
using internal::RenderedOptimScene;

constexpr int kSeeds = 10;

class RenderedScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto s = internal::makeRenderedOptimScene(0);
    ASSERT_TRUE(s.ok()) << s.status().toString();
    scene_ = std::move(s).value().release();
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }

  struct Run {
    ScenePose start, pose;
    OptimizerReport report;
    double start_tip_mm = 0, tip_mm = 0, start_object_mm = 0, object_mm = 0;
  };

  // Minimises `kind` of energy from the perturbed start of `seed`, with E_t's history at the
  // start (as the tracker does: it starts from the last pose).
  static Run run(const OptimizerOptions& options, std::uint64_t seed,
                 EnergyKind energy_kind = EnergyKind::kAlign) {
    const RenderedOptimScene& s = *scene_;
    Run r;
    r.start = r.pose = internal::perturbedStart(s.truth, seed);
    auto energy =
        CombinedEnergy::create(energy_kind, EnergyWeights::paper(), EnergyOptions::paper());
    EXPECT_TRUE(energy.ok());
    auto opt = Optimizer::create(options);
    EXPECT_TRUE(opt.ok()) << opt.status().toString();
    const EnergyInputs inputs = s.inputs(r.start);
    const Status status = (*opt)->minimize(**energy, inputs, &r.pose, &r.report);
    EXPECT_TRUE(status.ok()) << status.toString();
    r.start_tip_mm = internal::meanFingertipError(s.hand_model, r.start.hand, s.truth.hand);
    r.tip_mm = internal::meanFingertipError(s.hand_model, r.pose.hand, s.truth.hand);
    r.start_object_mm = internal::objectTranslationError(r.start, s.truth);
    r.object_mm = internal::objectTranslationError(r.pose, s.truth);
    return r;
  }

  static OptimizerOptions options(OptimizerKind kind, int iterations) {
    OptimizerOptions o;
    o.kind = kind;
    o.iterations = iterations;
    return o;
  }

  static RenderedOptimScene* scene_;
};

RenderedOptimScene* RenderedScene::scene_ = nullptr;

TEST_F(RenderedScene, TheSceneHasDataForHandAndBox) {
  EXPECT_GT(scene_->pipeline.handMixture().size(), 200);
  EXPECT_GT(scene_->pipeline.objectMixture().size(), 50);
  // The box hides a few hand Gaussians, not most.
  int visible = 0;
  for (int i = 0; i < kHandNumGaussians; ++i)
    visible += scene_->visibility.handVisibility(i) > 0.5f;
  EXPECT_GE(visible, 20);
}

TEST_F(RenderedScene, TenIterationsLowerTheEnergyFromEveryStart) {
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    double start = 0, final_energy = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Run r = run(options(kind, 10), seed);
      EXPECT_LT(r.report.final_energy, r.report.start_energy) << optimizerKindName(kind) << seed;
      EXPECT_EQ(r.report.evaluations, 11);
      EXPECT_TRUE(r.pose.finite());
      start += r.report.start_energy / kSeeds;
      final_energy += r.report.final_energy / kSeeds;
    }
    std::printf("E_align, %s, 10 iterations: mean %.0f -> %.0f over %d starts\n",
                optimizerKindName(kind), start, final_energy, kSeeds);
  }
}

TEST_F(RenderedScene, TheEnergyNeverIncreasesWithTheBudget) {
  // A run with budget k is the start of the run with budget k + 1 (both are deterministic), so
  // the energy reached may only go down as the budget grows.
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    double previous = run(options(kind, 1), 3).report.start_energy;
    for (int k = 1; k <= 25; ++k) {
      const Run r = run(options(kind, k), 3);
      EXPECT_LE(r.report.final_energy, previous) << optimizerKindName(kind) << " budget " << k;
      EXPECT_LE(r.report.final_energy, r.report.start_energy);
      previous = r.report.final_energy;
    }
  }
}

TEST_F(RenderedScene, HundredIterationsBringThePoseNearTheTruth) {
  // The minimum of E_a is not exactly at the true pose (the renderer draws surfaces, the model
  // is Gaussians): from the truth itself, 500 L-BFGS iterations end 9 mm (fingertips) and 4.7
  // mm (box) away. From the perturbed starts (27 mm, 10 mm) both kinds get within a few mm of
  // that.
  Run from_truth;
  {
    const RenderedOptimScene& s = *scene_;
    from_truth.pose = s.truth;
    auto energy =
        CombinedEnergy::create(EnergyKind::kAlign, EnergyWeights::paper(), EnergyOptions::paper());
    auto opt = Optimizer::create(options(OptimizerKind::kLbfgs, 500));
    ASSERT_TRUE(
        (*opt)->minimize(**energy, s.inputs(s.truth), &from_truth.pose, &from_truth.report).ok());
    from_truth.tip_mm =
        internal::meanFingertipError(s.hand_model, from_truth.pose.hand, s.truth.hand);
    from_truth.object_mm = internal::objectTranslationError(from_truth.pose, s.truth);
    std::printf(
        "E_align minimum found from the truth: fingertips %.1f mm, box %.1f mm off "
        "(E %.0f -> %.0f)\n",
        from_truth.tip_mm, from_truth.object_mm, from_truth.report.start_energy,
        from_truth.report.final_energy);
  }
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    double start_tip = 0, tip = 0, start_object = 0, object = 0, worst_tip = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Run r = run(options(kind, 100), seed);
      start_tip += r.start_tip_mm / kSeeds;
      tip += r.tip_mm / kSeeds;
      start_object += r.start_object_mm / kSeeds;
      object += r.object_mm / kSeeds;
      worst_tip = std::max(worst_tip, r.tip_mm);
      EXPECT_LT(r.tip_mm, r.start_tip_mm) << optimizerKindName(kind) << " seed " << seed;
    }
    std::printf(
        "%s, 100 iterations: fingertips %.1f -> %.1f mm (worst %.1f), box %.1f -> %.1f "
        "mm, mean of %d starts\n",
        optimizerKindName(kind), start_tip, tip, worst_tip, start_object, object, kSeeds);
    EXPECT_LT(tip, 0.6 * start_tip) << optimizerKindName(kind);
    EXPECT_LT(tip, from_truth.tip_mm + 5.0);
    EXPECT_LT(object, 0.7 * start_object);
    EXPECT_LT(object, from_truth.object_mm + 3.0);
  }
}

TEST_F(RenderedScene, LbfgsGetsLowerThanGradientDescentForTheSameEvaluations) {
  for (int iterations : {10, 20}) {
    int lbfgs_wins = 0;
    double gd_mean = 0, lbfgs_mean = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Run gd = run(options(OptimizerKind::kGradientDescent, iterations), seed);
      const Run lb = run(options(OptimizerKind::kLbfgs, iterations), seed);
      EXPECT_EQ(gd.report.evaluations, lb.report.evaluations);
      lbfgs_wins += lb.report.final_energy < gd.report.final_energy;
      gd_mean += gd.report.final_energy / kSeeds;
      lbfgs_mean += lb.report.final_energy / kSeeds;
    }
    std::printf(
        "%d iterations: L-BFGS below gradient descent on %d of %d starts; mean E "
        "%.0f (L-BFGS) vs %.0f (gradient descent)\n",
        iterations, lbfgs_wins, kSeeds, lbfgs_mean, gd_mean);
    EXPECT_GE(lbfgs_wins, kSeeds / 2 + 1);
    EXPECT_LT(lbfgs_mean, gd_mean);
  }
}

TEST_F(RenderedScene, LabelAndValEnergiesGoDownToo) {
  for (EnergyKind kind : {EnergyKind::kLabel, EnergyKind::kVal}) {
    for (OptimizerKind opt : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
      const Run r = run(options(opt, 10), 2, kind);
      EXPECT_LT(r.report.final_energy, r.report.start_energy) << optimizerKindName(opt);
    }
  }
}

TEST_F(RenderedScene, FixedLeversWorkToo) {
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    OptimizerOptions o = options(kind, 20);
    o.scaling = ParameterScaling::kLevers;
    const Run r = run(o, 4);
    EXPECT_LT(r.report.final_energy, r.report.start_energy) << optimizerKindName(kind);
    EXPECT_LT(r.tip_mm, r.start_tip_mm) << optimizerKindName(kind);
  }
}

TEST_F(RenderedScene, WithoutAnObjectTheObjectPoseStaysPut) {
  const RenderedOptimScene& s = *scene_;
  const ScenePose start = internal::perturbedStart(s.truth, 5);
  EnergyInputs inputs = s.inputs(start);
  inputs.object_model = nullptr;
  inputs.object_data = nullptr;
  inputs.object_visibility = nullptr;
  auto energy =
      CombinedEnergy::create(EnergyKind::kAlign, EnergyWeights::paper(), EnergyOptions::paper());
  for (OptimizerKind kind : {OptimizerKind::kGradientDescent, OptimizerKind::kLbfgs}) {
    auto opt = Optimizer::create(options(kind, 10));
    ScenePose pose = start;
    OptimizerReport report;
    ASSERT_TRUE((*opt)->minimize(**energy, inputs, &pose, &report).ok());
    EXPECT_LT(report.final_energy, report.start_energy);
    EXPECT_LT((pose.object.translation - start.object.translation).norm(), 1e-9);
    EXPECT_LT((pose.object.rotation - start.object.rotation).norm(), 1e-9);
  }
}

}  // namespace

// Bad inputs to the energy terms: EnergyInputs::validate and EnergyTerm::evaluate name what is
// wrong, write nothing, and leave the term usable; the options' messages name their field;
// CombinedEnergy::create rejects bad weights and leaves out terms of weight 0.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "energy/energy_test_scenes.h"
#include "energy/terms.h"
#include "hotrack/gradient_check.h"

namespace hotrack::energy_test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

#define EXPECT_ERROR_NAMES(status_expr, part)                                       \
  do {                                                                              \
    const ::hotrack::Status s_ = (status_expr);                                     \
    EXPECT_EQ(s_.code(), ::hotrack::StatusCode::kInvalidArgument) << s_.toString(); \
    EXPECT_TRUE(contains(s_.message(), part))                                       \
        << "'" << s_.message() << "' lacks '" << part << "'";                       \
  } while (false)

class EnergyInputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = randomScene(41, 4, 3, 8);
    ASSERT_TRUE(s.ok()) << s.status().toString();
    scene_ = std::move(*s);
    state_ = randomState(*scene_, 3);
    good_ = stateInputs(*scene_, state_);
    ASSERT_TRUE(good_.validate().ok()) << good_.validate().toString();
    ASSERT_GE(good_.touch_count, 1);
  }

  std::unique_ptr<EnergyScene> scene_;
  EnergyState state_;
  EnergyInputs good_;
};

// Every term, and the combinations.
std::vector<std::unique_ptr<EnergyTerm>> allTerms() {
  std::vector<std::unique_ptr<EnergyTerm>> terms;
  terms.push_back(std::make_unique<AlignmentTerm>());
  terms.push_back(std::make_unique<SemanticTerm>());
  terms.push_back(std::make_unique<JointLimitTerm>());
  terms.push_back(std::make_unique<TemporalTerm>());
  terms.push_back(std::make_unique<ContactTerm>());
  terms.push_back(std::make_unique<OcclusionTerm>());
  for (EnergyKind kind : {EnergyKind::kAlign, EnergyKind::kLabel, EnergyKind::kVal}) {
    auto e = CombinedEnergy::create(kind);
    EXPECT_TRUE(e.ok());
    terms.push_back(std::move(*e));
  }
  return terms;
}

TEST_F(EnergyInputsTest, ErrorsNameWhatIsWrongAndWriteNothing) {
  std::array<float, kHandNumGaussians> bad_visibility = scene_->hand_visibility;
  bad_visibility[3] = 1.5f;
  std::array<float, kHandNumGaussians> nan_occlusion = state_.occlusion_weights;
  nan_occlusion[7] = std::nanf("");
  std::vector<float> bad_object_visibility = scene_->object_visibility;
  bad_object_visibility[2] = -0.1f;
  std::vector<TouchConstraint> bad_touch = scene_->touches;
  bad_touch[0].object_gaussian = 99;
  std::vector<TouchConstraint> bad_hand_touch = scene_->touches;
  bad_hand_touch[0].hand_gaussian = 30;
  std::vector<TouchConstraint> bad_target = scene_->touches;
  bad_target[0].target_mm = -1;
  DataMixture unfinished;
  unfinished.reserve(4);
  for (int i = 0; i < 3; ++i) unfinished.push(0, 0, 400, 5, kDataLabelHand, 1, 0, 0, 1, 1);

  struct Case {
    const char* what;
    std::function<void(EnergyInputs*, ScenePose*)> breakIt;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"null hand model", [](EnergyInputs* in, ScenePose*) { in->hand_model = nullptr; },
       "hand_model is null"},
      {"NaN pose", [](EnergyInputs*, ScenePose* p) { p->hand.angles[4] = kNaN; },
       "pose is not finite"},
      {"infinite object pose",
       [](EnergyInputs*, ScenePose* p) { p->object.translation.y() = kInf; }, "pose is not finite"},
      {"non-finite previous pose",
       [](EnergyInputs* in, ScenePose*) { in->previous.hand.translation.x() = kInf; },
       "previous pose is not finite"},
      {"non-finite before_previous pose",
       [](EnergyInputs* in, ScenePose*) { in->before_previous.object.rotation(0, 0) = kNaN; },
       "before_previous pose is not finite"},
      {"visibility out of range",
       [&](EnergyInputs* in, ScenePose*) { in->hand_visibility = bad_visibility.data(); },
       "hand_visibility[3] = 1.5: must be in [0, 1]"},
      {"object visibility out of range",
       [&](EnergyInputs* in, ScenePose*) { in->object_visibility = bad_object_visibility.data(); },
       "object_visibility[2]"},
      {"NaN occlusion weight",
       [&](EnergyInputs* in, ScenePose*) { in->occlusion_weights = nan_occlusion.data(); },
       "occlusion_weights[7]"},
      {"touch object index out of range",
       [&](EnergyInputs* in, ScenePose*) { in->touches = bad_touch.data(); },
       "touches[0].object_gaussian = 99"},
      {"touch hand index out of range",
       [&](EnergyInputs* in, ScenePose*) { in->touches = bad_hand_touch.data(); },
       "touches[0].hand_gaussian = 30"},
      {"negative touch target",
       [&](EnergyInputs* in, ScenePose*) { in->touches = bad_target.data(); },
       "touches[0].target_mm = -1"},
      {"touch count without list",
       [](EnergyInputs* in, ScenePose*) {
         in->touches = nullptr;
         in->touch_count = 2;
       },
       "touch_count = 2"},
      {"negative touch count", [](EnergyInputs* in, ScenePose*) { in->touch_count = -1; },
       "touch_count = -1"},
      {"unpadded mixture", [&](EnergyInputs* in, ScenePose*) { in->hand_data = &unfinished; },
       "hand_data is not padded"},
      {"non-finite data self overlap",
       [](EnergyInputs* in, ScenePose*) { in->data_self_overlap = kNaN; }, "data_self_overlap"},
  };

  for (auto& term : allTerms()) {
    double good_value = 0;
    std::array<double, kSceneNumParams> good_gradient{};
    ASSERT_TRUE(term->evaluate(good_, state_.pose, &good_value, good_gradient.data()).ok());
    for (const Case& c : cases) {
      EnergyInputs in = good_;
      ScenePose pose = state_.pose;
      c.breakIt(&in, &pose);
      const bool pose_case = contains(c.what, "pose") && !contains(c.what, "previous");
      if (!pose_case) EXPECT_ERROR_NAMES(in.validate(), c.message);
      double v = 123.0;
      std::array<double, kSceneNumParams> g;
      g.fill(7.0);
      EXPECT_ERROR_NAMES(term->evaluate(in, pose, &v, g.data()), c.message);
      EXPECT_EQ(v, 123.0) << term->name() << ": " << c.what;
      for (double x : g) EXPECT_EQ(x, 7.0) << term->name() << ": " << c.what;
      EXPECT_ERROR_NAMES(term->evaluate(in, pose, &v, nullptr), c.message);
      // The term still evaluates the good inputs exactly as before.
      double again = 0;
      std::array<double, kSceneNumParams> g_again{};
      ASSERT_TRUE(term->evaluate(good_, state_.pose, &again, g_again.data()).ok());
      EXPECT_EQ(again, good_value) << term->name() << " after " << c.what;
      EXPECT_EQ(g_again, good_gradient) << term->name() << " after " << c.what;
    }
    // A null value pointer.
    const std::string expected = std::string(term->name()) + ": value is null";
    EXPECT_ERROR_NAMES(term->evaluate(good_, state_.pose, nullptr, good_gradient.data()), expected);
  }
}

TEST_F(EnergyInputsTest, OptionalInputsMayBeNull) {
  EnergyInputs in;
  in.hand_model = &scene_->hand_model;
  EXPECT_TRUE(in.validate().ok());
  for (auto& term : allTerms()) {
    double v = -1;
    std::array<double, kSceneNumParams> g{};
    ASSERT_TRUE(term->evaluate(in, state_.pose, &v, g.data()).ok()) << term->name();
    EXPECT_TRUE(std::isfinite(v)) << term->name();
    // No object: its six gradient entries are 0.
    for (int k = kSceneObjectOffset; k < kSceneNumParams; ++k)
      EXPECT_EQ(g[std::size_t(k)], 0.0) << term->name() << " " << sceneParamName(k);
  }
}

TEST(EnergyOptionsValidate, MessagesNameTheField) {
  EnergyWeights w;
  EXPECT_TRUE(w.validate().ok());
  w.semantic = -1;
  EXPECT_ERROR_NAMES(w.validate(), "weights.semantic = -1: must be finite and >= 0");
  w = EnergyWeights{};
  w.limits = kNaN;
  EXPECT_ERROR_NAMES(w.validate(), "weights.limits");
  w = EnergyWeights{};
  w.temporal = kInf;
  EXPECT_ERROR_NAMES(w.validate(), "weights.temporal");
  w = EnergyWeights{};
  w.contact = -1e-9;
  EXPECT_ERROR_NAMES(w.validate(), "weights.contact");
  w = EnergyWeights{};
  w.occlusion = -2;
  EXPECT_ERROR_NAMES(w.validate(), "weights.occlusion");
  w = EnergyWeights{};
  w.silhouette = -1;
  EXPECT_ERROR_NAMES(w.validate(), "weights.silhouette");
  w = EnergyWeights{};
  w.hand_silhouette = std::nan("");
  EXPECT_ERROR_NAMES(w.validate(), "weights.hand_silhouette");

  EnergyOptions o;
  EXPECT_TRUE(o.validate().ok());
  o.semantic_cutoff_mm = 0;
  EXPECT_ERROR_NAMES(o.validate(), "energy.semantic_cutoff_mm = 0: must be > 0");
  o.semantic_cutoff_mm = kNaN;
  EXPECT_ERROR_NAMES(o.validate(), "energy.semantic_cutoff_mm");
  o = EnergyOptions{};
  o.precision = static_cast<EnergyPrecision>(7);
  EXPECT_ERROR_NAMES(o.validate(), "energy.precision");

  GradientCheckOptions g;
  EXPECT_TRUE(g.validate().ok());
  g.translation_step_mm = 0;
  EXPECT_ERROR_NAMES(g.validate(), "gradient_check.translation_step_mm = 0");
  g = GradientCheckOptions{};
  g.angle_step_rad = -1;
  EXPECT_ERROR_NAMES(g.validate(), "gradient_check.angle_step_rad = -1");
  g = GradientCheckOptions{};
  g.tolerance = 1;
  EXPECT_ERROR_NAMES(g.validate(), "gradient_check.tolerance = 1");
  g = GradientCheckOptions{};
  g.absolute_floor_fraction = kNaN;
  EXPECT_ERROR_NAMES(g.validate(), "gradient_check.absolute_floor_fraction");

  TouchOptions t;
  t.release_factor = 0.5;
  EXPECT_ERROR_NAMES(t.validate(), "touch.release_factor = 0.5: must be in (1, 10]");
}

// Every weight and option has a finite upper bound: 1e300 used to be accepted (and overflowed
// the weighted sum at track()).
TEST(EnergyOptionsValidate, EveryFieldHasAFiniteUpperBound) {
  using Field = double EnergyWeights::*;
  const std::pair<const char*, Field> weights[] = {
      {"weights.limits", &EnergyWeights::limits},
      {"weights.temporal", &EnergyWeights::temporal},
      {"weights.semantic", &EnergyWeights::semantic},
      {"weights.contact", &EnergyWeights::contact},
      {"weights.occlusion", &EnergyWeights::occlusion},
      {"weights.silhouette", &EnergyWeights::silhouette},
      {"weights.hand_silhouette", &EnergyWeights::hand_silhouette},
      {"weights.coverage", &EnergyWeights::coverage},
  };
  for (const auto& [name, field] : weights) {
    SCOPED_TRACE(name);
    EnergyWeights w;
    w.*field = kMaxEnergyWeight;
    EXPECT_TRUE(w.validate().ok()) << w.validate().toString();
    w.*field = 0;
    EXPECT_TRUE(w.validate().ok()) << w.validate().toString();
    for (double bad : {1e300, 1.000001e6, std::numeric_limits<double>::max()}) {
      w.*field = bad;
      EXPECT_ERROR_NAMES(w.validate(), std::string(name) + " = ");
      EXPECT_ERROR_NAMES(w.validate(), "must be finite and >= 0, at most 1e6");
    }
  }
  EnergyWeights w;
  w.occlusion = 1e300;
  EXPECT_ERROR_NAMES(w.validate(),
                     "weights.occlusion = 1e+300: must be finite and >= 0, at most 1e6");
  EXPECT_FALSE(CombinedEnergy::create(EnergyKind::kVal, w).ok());

  EnergyOptions o;
  o.semantic_cutoff_mm = 1e5;
  EXPECT_TRUE(o.validate().ok()) << o.validate().toString();
  o.semantic_cutoff_mm = 1e300;
  EXPECT_ERROR_NAMES(o.validate(), "energy.semantic_cutoff_mm = 1e+300: must be > 0, at most 1e5");
  // The others were bounded already; kept so here.
  const std::pair<const char*, double EnergyOptions::*> options[] = {
      {"energy.self_overlap_weight", &EnergyOptions::self_overlap_weight},
      {"energy.object_self_overlap_weight", &EnergyOptions::object_self_overlap_weight},
      {"energy.coverage_softness_mm", &EnergyOptions::coverage_softness_mm},
      {"energy.coverage_outlier_mm", &EnergyOptions::coverage_outlier_mm},
  };
  for (const auto& [name, field] : options) {
    EnergyOptions bad;
    bad.*field = 1e300;
    EXPECT_ERROR_NAMES(bad.validate(), name);
  }
}

TEST_F(EnergyInputsTest, CheckGradientRejectsBadOptionsAndInputs) {
  AlignmentTerm term;
  GradientCheckOptions bad;
  bad.tolerance = 0;
  EXPECT_ERROR_NAMES(checkGradient(term, good_, state_.pose, bad).status(),
                     "gradient_check.tolerance");
  EnergyInputs in = good_;
  in.hand_model = nullptr;
  EXPECT_ERROR_NAMES(checkGradient(term, in, state_.pose).status(), "hand_model is null");
  EXPECT_STREQ(sceneParamName(0), "hand.translation_x");
  EXPECT_STREQ(sceneParamName(dofIndex(HandDof::kIndexPipFlexion)), "hand.index_pip_flexion");
  EXPECT_STREQ(sceneParamName(kSceneObjectOffset), "object.translation_x");
  EXPECT_STREQ(sceneParamName(31), "object.rotation_z");
  EXPECT_STREQ(sceneParamName(32), "unknown");
  EXPECT_STREQ(sceneParamName(-1), "unknown");
}

TEST(ScenePoseIncrement, RejectsNullAndNonFinite) {
  ScenePose pose;
  const ScenePose before = pose;
  EXPECT_ERROR_NAMES(pose.applyIncrement(nullptr), "delta is null");
  std::array<double, kSceneNumParams> delta{};
  delta[29] = kNaN;
  EXPECT_ERROR_NAMES(pose.applyIncrement(delta.data()), "delta[29]");
  EXPECT_EQ(pose.toVector(), before.toVector());
  delta[29] = 0;
  delta[0] = 2;
  delta[kSceneObjectOffset + 2] = -3;
  ASSERT_TRUE(pose.applyIncrement(delta.data()).ok());
  EXPECT_EQ(pose.hand.translation.x(), 2.0);
  EXPECT_EQ(pose.object.translation.z(), -3.0);
  EXPECT_EQ(pose.toVector()[std::size_t(kSceneObjectOffset + 2)], -3.0);
}

TEST(CombinedEnergyCreate, RejectsBadWeightsAndLeavesOutZeroWeights) {
  EnergyWeights bad;
  bad.contact = -1;
  auto e = CombinedEnergy::create(EnergyKind::kAlign, bad);
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(contains(e.status().message(), "weights.contact = -1")) << e.status().message();
  EnergyOptions bad_options;
  bad_options.semantic_cutoff_mm = -5;
  e = CombinedEnergy::create(EnergyKind::kLabel, EnergyWeights{}, bad_options);
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(contains(e.status().message(), "energy.semantic_cutoff_mm")) << e.status().message();
  e = CombinedEnergy::create(static_cast<EnergyKind>(9));
  EXPECT_FALSE(e.ok());

  auto names = [](const CombinedEnergy& c) {
    std::string s;
    for (int i = 0; i < c.termCount(); ++i) s += std::string(c.term(i).name()) + " ";
    return s;
  };
  struct Expect {
    EnergyKind kind;
    const char* name;
    const char* terms;
  };
  for (const Expect& x :
       {Expect{EnergyKind::kAlign, "align",
               "alignment joint_limits temporal contact occlusion coverage silhouette "},
        Expect{EnergyKind::kLabel, "label", "alignment semantic joint_limits coverage silhouette "},
        Expect{EnergyKind::kVal, "val", "alignment joint_limits "}}) {
    e = CombinedEnergy::create(x.kind);
    ASSERT_TRUE(e.ok());
    EXPECT_STREQ((*e)->name(), x.name);
    EXPECT_EQ(names(**e), x.terms);
  }
  // The default weights (the paper's for these terms).
  e = CombinedEnergy::create(EnergyKind::kAlign);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ((*e)->termWeight(0), 1.0);
  EXPECT_EQ((*e)->termWeight(1), 0.1);
  EXPECT_EQ((*e)->termWeight(3), 5e-7);

  EnergyWeights zero;
  zero.contact = 0;
  zero.temporal = 0;
  zero.silhouette = 0;
  zero.coverage = 0;
  e = CombinedEnergy::create(EnergyKind::kAlign, zero);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ((*e)->termCount(), 3);
  EXPECT_EQ(names(**e), "alignment joint_limits occlusion ");
  zero = EnergyWeights{};
  zero.semantic = 0;
  zero.limits = 0;
  zero.silhouette = 0;
  zero.coverage = 0;
  e = CombinedEnergy::create(EnergyKind::kLabel, zero);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ((*e)->termCount(), 1);
}

TEST_F(EnergyInputsTest, CombinedValueIsTheWeightedSumOfItsTerms) {
  EnergyWeights w;
  w.limits = 0.3;
  w.temporal = 0.2;
  w.contact = 1e-6;
  w.occlusion = 2.0;
  w.hand_silhouette = 0.003;
  w.coverage = 0.02;
  w.semantic = 1e-6;
  for (EnergyKind kind : {EnergyKind::kAlign, EnergyKind::kLabel, EnergyKind::kVal}) {
    auto e = CombinedEnergy::create(kind, w);
    ASSERT_TRUE(e.ok());
    double total = 0;
    std::array<double, kSceneNumParams> g{};
    ASSERT_TRUE((*e)->evaluate(good_, state_.pose, &total, g.data()).ok());
    ASSERT_EQ(int((*e)->lastTermValues().size()), (*e)->termCount());
    double sum = 0;
    std::array<double, kSceneNumParams> g_sum{};
    for (int i = 0; i < (*e)->termCount(); ++i) {
      const std::string name = (*e)->term(i).name();
      std::unique_ptr<EnergyTerm> alone;
      if (name == "alignment") alone = std::make_unique<AlignmentTerm>();
      if (name == "semantic") alone = std::make_unique<SemanticTerm>();
      if (name == "joint_limits") alone = std::make_unique<JointLimitTerm>();
      if (name == "temporal") alone = std::make_unique<TemporalTerm>();
      if (name == "contact") alone = std::make_unique<ContactTerm>();
      if (name == "occlusion") alone = std::make_unique<OcclusionTerm>();
      if (name == "silhouette") alone = std::make_unique<SilhouetteTerm>();
      if (name == "hand_silhouette") alone = std::make_unique<HandSilhouetteTerm>();
      if (name == "coverage") alone = std::make_unique<DataCoverageTerm>();
      ASSERT_NE(alone, nullptr) << name;
      double v = 0;
      std::array<double, kSceneNumParams> gi{};
      ASSERT_TRUE(alone->evaluate(good_, state_.pose, &v, gi.data()).ok());
      EXPECT_DOUBLE_EQ((*e)->lastTermValues()[std::size_t(i)], v) << name;
      sum += (*e)->termWeight(i) * v;
      for (int k = 0; k < kSceneNumParams; ++k)
        g_sum[std::size_t(k)] += (*e)->termWeight(i) * gi[std::size_t(k)];
    }
    EXPECT_NEAR(total, sum, 1e-12 * std::abs(sum)) << (*e)->name();
    double norm = 0;
    for (double x : g_sum) norm += x * x;
    for (int k = 0; k < kSceneNumParams; ++k)
      EXPECT_NEAR(g[std::size_t(k)], g_sum[std::size_t(k)], 1e-10 * std::sqrt(norm))
          << (*e)->name() << " " << sceneParamName(k);
  }
}

}  // namespace
}  // namespace hotrack::energy_test

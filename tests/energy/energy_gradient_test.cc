// The analytic gradients of every energy term against central differences (checkGradient), on
// rendered frames and on random mixtures at seeded random states; the value-only path against
// the value-and-gradient path; a step along the negative gradient; the float kernels (kFast)
// against the double loops (kReference); and a checker that catches wrong gradients.
//
// Why two kinds of gradient check. PosedScene hands the pair loops of E_a and E_s the posed
// model means as float (the kernels' input arrays), in both precisions, so E(X) of those terms
// moves in steps of a float ulp of the means (3e-5 mm at 300–500 mm from the camera); a
// difference quotient at the checker's default 1e-3 mm carries rounding noise of ~1e-2 of the
// gradient (measured: kReference and kFast alike, so the kernels' float sums are not the
// limit). Hence:
//  * tight: test-local double-precision E_a and E_s (DoubleAlignmentTerm, DoubleSemanticTerm:
//    Eq. 5–7 written out here from the double means of the same PosedScene, through the same
//    SceneGradient::chain) pass checkGradient at the default steps (1e-3 mm, 1e-5 rad) with
//    tolerance 1e-5 (floor 1e-4 of the largest component); and the library's AlignmentTerm /
//    SemanticTerm gradients equal theirs to within what rounding the means to float explains
//    (ProductionEqualsDouble);
//  * direct: checkGradient on the library's terms themselves. The parameter priors E_p, E_t,
//    E_c, E_o read the double pose: steps 1e-2 mm / 1e-4 rad (E_c: the defaults), tolerance
//    1e-6 with a floor of 1e-4 of the largest component (E_d's double reference loop, which
//    reads the double means too, at 1e-5: its hinge). E_a, E_s, the combined energies (both
//    precisions) and E_d's float kernel (kFast: it rounds the means to float like E_a's, the
//    same noise): steps 0.1 mm / 1e-3 rad (a point 100 mm from the wrist moves
//    0.1 mm: rounding noise ~3e-4 of the gradient, truncation ~h²/6s < 1e-4 with s = σ_i² + σ_j²
//    >= ~10 mm², and few E_s pairs cross the r_max kink within a step), a floor of 1e-2 of the
//    largest component and tolerance 3e-2; in addition the error relative to the largest
//    component must stay below 2e-3.
//    ReferenceTermsPassTheDefaultCheck is the tight check of the library's kReference terms at
//    the checker's defaults (1e-5; the reference loops read the posed model's double means).
// The worst errors per term and scene kind are printed ("[gradient] …").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "energy/energy_test_scenes.h"
#include "energy/posed_scene.h"
#include "energy/terms.h"
#include "hotrack/gradient_check.h"

namespace hotrack::energy_test {
namespace {

constexpr int kStatesPerScene = 7;  // 3 scenes per kind: 21 states per term and kind

struct SceneSet {
  std::vector<std::unique_ptr<EnergyScene>> rendered;
  std::vector<std::unique_ptr<EnergyScene>> random;
  std::string error;
};

// Built once per process: rendering and the input stage take some tens of milliseconds.
const SceneSet& scenes() {
  static const SceneSet set = [] {
    SceneSet s;
    struct Frame {
      BenchmarkSequence kind;
      double t;
      bool classified;
    };
    for (const Frame& f : {Frame{BenchmarkSequence::kRigid, 2.0, false},
                           Frame{BenchmarkSequence::kRotate, 4.0, true},
                           Frame{BenchmarkSequence::kPinch, 3.0, true}}) {
      auto scene = renderedScene(f.kind, f.t, f.classified);
      if (!scene.ok()) {
        s.error += scene.status().toString() + "\n";
        continue;
      }
      s.rendered.push_back(std::move(*scene));
    }
    for (std::uint64_t seed : {11u, 12u, 13u}) {
      auto scene = randomScene(seed);
      if (!scene.ok()) {
        s.error += scene.status().toString() + "\n";
        continue;
      }
      s.random.push_back(std::move(*scene));
    }
    return s;
  }();
  return set;
}

enum class SceneKind { kRendered, kRandom };

const char* kindName(SceneKind k) { return k == SceneKind::kRendered ? "rendered" : "random"; }

const std::vector<std::unique_ptr<EnergyScene>>& scenesOf(SceneKind k) {
  return k == SceneKind::kRendered ? scenes().rendered : scenes().random;
}

std::uint64_t stateSeed(SceneKind k, std::size_t scene, int state) {
  return 1000u * (k == SceneKind::kRendered ? 1u : 2u) + 100u * scene + std::uint64_t(state);
}

const char* const kTermNames[] = {"alignment", "semantic", "joint_limits", "temporal",
                                  "contact",   "occlusion", "coverage",    "align",
                                  "label",     "val"};

std::unique_ptr<EnergyTerm> makeTerm(const std::string& name, EnergyPrecision precision) {
  EnergyOptions options = EnergyOptions::paper();  // as the double references compute it
  options.precision = precision;
  if (name == "alignment") return std::make_unique<AlignmentTerm>(options);
  if (name == "semantic") return std::make_unique<SemanticTerm>(options);
  if (name == "joint_limits") return std::make_unique<JointLimitTerm>();
  if (name == "temporal") return std::make_unique<TemporalTerm>();
  if (name == "contact") return std::make_unique<ContactTerm>();
  if (name == "occlusion") return std::make_unique<OcclusionTerm>();
  if (name == "coverage") return std::make_unique<DataCoverageTerm>(options);
  const EnergyKind kind = name == "align"   ? EnergyKind::kAlign
                          : name == "label" ? EnergyKind::kLabel
                                            : EnergyKind::kVal;
  EnergyWeights weights;
  weights.coverage = 0.015;  // the tracker's; E_d is off by default
  auto e = CombinedEnergy::create(kind, weights, options);
  EXPECT_TRUE(e.ok()) << e.status().toString();
  return e.ok() ? std::unique_ptr<EnergyTerm>(std::move(*e)) : nullptr;
}

// Terms whose loops run in float kernels at this precision: the pair terms in both (their
// reference loops read the means rounded to float too), E_d in kFast only.
bool usesKernels(const std::string& name, EnergyPrecision precision) {
  if (name == "coverage") return precision == EnergyPrecision::kFast;
  return name != "joint_limits" && name != "temporal" && name != "contact" && name != "occlusion";
}

GradientCheckOptions checkOptions(const std::string& term, EnergyPrecision precision) {
  GradientCheckOptions o;
  if (!usesKernels(term, precision)) {
    // E_p, E_o and E_t are quadratic in the translations and angles, and E_t's rotation log is
    // smooth at the scale of 0.1 rad: steps 10× the defaults cut the rounding noise of E
    // (~1e-16 · E / h) tenfold at no truncation cost. E_c is quartic in the means and up to
    // ~1e7 mm⁴ at the perturbed states: the default steps keep its truncation < 1e-7.
    if (term != "contact" && term != "coverage") {
      o.translation_step_mm = 1e-2;
      o.angle_step_rad = 1e-4;
    }
    o.tolerance = 1e-6;
    o.absolute_floor_fraction = 1e-4;
    // E_d's hinge max(0, s)² has a jump in its second derivative where a data Gaussian meets
    // the model's surface: a central difference across it errs in proportion to the step,
    // hence the default steps and 1e-5.
    if (term == "coverage") o.tolerance = 1e-5;
    return o;
  }
  o.translation_step_mm = 0.1;
  o.angle_step_rad = 1e-3;
  o.tolerance = 3e-2;
  o.absolute_floor_fraction = 1e-2;
  return o;
}

// The largest |analytic − numeric| over the parameters, relative to the largest |numeric|.
double scaleRelativeError(const GradientCheckReport& r) {
  double largest = 0, diff = 0;
  for (const GradientCheckEntry& e : r.entries) {
    largest = std::max(largest, std::abs(e.numeric));
    diff = std::max(diff, std::abs(e.analytic - e.numeric));
  }
  return largest > 0 ? diff / largest : diff;
}

constexpr double kScaleTolerance = 2e-3;

const char* precisionName(EnergyPrecision p) {
  return p == EnergyPrecision::kFast ? "fast" : "reference";
}

// The scenes are what the tests claim: data for both models, touches, partial visibility.
TEST(EnergyScenes, HaveDataTouchesAndOcclusion) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  ASSERT_EQ(scenes().rendered.size(), 3u);
  ASSERT_EQ(scenes().random.size(), 3u);
  for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
    for (const auto& scene : scenesOf(kind)) {
      int hidden = 0;
      for (float f : scene->hand_visibility) hidden += f < 1.0f;
      std::printf(
          "[scene] %-24s hand data %4d, object data %4d, object Gaussians %2d, "
          "touches %zu, hand Gaussians with f < 1: %d\n",
          scene->name.c_str(), scene->hand_data.size(), scene->object_data.size(),
          scene->object_model.gaussianCount(), scene->touches.size(), hidden);
      EXPECT_GT(scene->hand_data.size(), 50) << scene->name;
      EXPECT_GT(scene->object_data.size(), 5) << scene->name;
      EXPECT_GE(scene->touches.size(), 1u) << scene->name;
      EXPECT_GT(hidden, 0) << scene->name;
      EXPECT_TRUE(scene->inputs().validate().ok()) << scene->name;
      if (scene->name.find("+labels") != std::string::npos) {
        int parts = 0;  // hand data classified to a part (E_s sees labels and p < 1)
        for (int i = 0; i < scene->hand_data.size(); ++i)
          parts += scene->hand_data.label()[i] >= std::uint8_t(PartLabel::kPalm) &&
                   scene->hand_data.label()[i] <= std::uint8_t(PartLabel::kLittle);
        EXPECT_GT(parts, scene->hand_data.size() / 2) << scene->name;
      }
    }
  }
}

// ---- 1. checkGradient on every term ----

struct GradientCase {
  const char* term;
  EnergyPrecision precision;
};

class GradientCheck : public ::testing::TestWithParam<GradientCase> {};

TEST_P(GradientCheck, MatchesCentralDifferences) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  const GradientCase c = GetParam();
  std::unique_ptr<EnergyTerm> term = makeTerm(c.term, c.precision);
  ASSERT_NE(term, nullptr);
  const GradientCheckOptions options = checkOptions(c.term, c.precision);
  for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
    const auto& list = scenesOf(kind);
    double worst = 0, worst_scale = 0;
    std::string worst_where;
    int states = 0;
    for (std::size_t si = 0; si < list.size(); ++si) {
      for (int k = 0; k < kStatesPerScene; ++k) {
        const EnergyState state = randomState(*list[si], stateSeed(kind, si, k));
        const EnergyInputs inputs = stateInputs(*list[si], state);
        Expected<GradientCheckReport> report = checkGradient(*term, inputs, state.pose, options);
        ASSERT_TRUE(report.ok()) << report.status().toString();
        ++states;
        EXPECT_TRUE(report->passed) << c.term << " " << precisionName(c.precision) << " on "
                                    << list[si]->name << " state " << k << "\n"
                                    << report->summary();
        const double scale = scaleRelativeError(*report);
        EXPECT_LE(scale, usesKernels(c.term, c.precision)    ? kScaleTolerance
                         : c.term == std::string("coverage") ? 1e-5
                                                             : 1e-6)
            << c.term << " on " << list[si]->name << " state " << k << "\n"
            << report->summary();
        worst_scale = std::max(worst_scale, scale);
        if (report->max_relative_error >= worst) {
          worst = report->max_relative_error;
          worst_where = list[si]->name + " state " + std::to_string(k) + " at " +
                        sceneParamName(report->worst_parameter);
        }
      }
    }
    EXPECT_GE(states, 20);
    char line[320];
    std::snprintf(line, sizeof line,
                  "[gradient] %-12s %-9s %-8s %2d states  worst rel %.2e (tol %.0e, floor %.0e; "
                  "%s), worst |Δ|/max|g| %.2e\n",
                  c.term, precisionName(c.precision), kindName(kind), states, worst,
                  options.tolerance, options.absolute_floor_fraction, worst_where.c_str(),
                  worst_scale);
    std::cout << line;
  }
}

std::vector<GradientCase> allCases() {
  std::vector<GradientCase> cases;
  for (EnergyPrecision p : {EnergyPrecision::kReference, EnergyPrecision::kFast})
    for (const char* t : kTermNames) cases.push_back({t, p});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllTerms, GradientCheck, ::testing::ValuesIn(allCases()),
                         [](const ::testing::TestParamInfo<GradientCase>& info) {
                           return std::string(info.param.term) + "_" +
                                  precisionName(info.param.precision);
                         });

// ---- Tight: Eq. 5–7 in double precision through the same PosedScene and chain ----

// The posed model of one kind (hand or object) in double: means, σ², weights f_i, labels.
struct DoubleModel {
  std::vector<Eigen::Vector3d> mean;
  std::vector<double> sigma2, weight;
  std::vector<std::uint8_t> label;
};

DoubleModel doubleModel(const internal::PosedScene& scene, bool hand) {
  DoubleModel m;
  const EnergyInputs& in = scene.inputs();
  if (hand) {
    for (int g = 0; g < kHandNumGaussians; ++g) {
      const IsotropicGaussian& h = scene.hand().gaussians[std::size_t(g)];
      m.mean.push_back(h.mean);
      m.sigma2.push_back(h.sigma * h.sigma);
      m.weight.push_back(in.hand_visibility ? double(in.hand_visibility[g]) : 1.0);
      m.label.push_back(std::uint8_t(scene.handModel().gaussian(g).part));
    }
  } else {
    for (int g = 0; g < scene.objectCount(); ++g) {
      const double sigma = in.object_model->localGaussians()[std::size_t(g)].sigma;
      m.mean.push_back(scene.objectMeans()[std::size_t(g)]);
      m.sigma2.push_back(sigma * sigma);
      m.weight.push_back(in.object_visibility ? double(in.object_visibility[g]) : 1.0);
      m.label.push_back(std::uint8_t(PartLabel::kObject));
    }
  }
  return m;
}

// (2π a b / (a + b))^{3/2} exp(−d² / 2(a + b)): ∫ of two unnormalised Gaussians' product.
double overlap(double d2, double a, double b) {
  const double q = 2.0 * 3.14159265358979323846 * a * b / (a + b);
  return q * std::sqrt(q) * std::exp(-d2 / (2.0 * (a + b)));
}

double* meanGradient(internal::SceneGradient* g, bool hand, int i) {
  return hand ? g->handMean(i) : g->objectMean(i);
}

// E_a, Eq. (5): Σ_ij f_i f_j O(h_i, h_j) − 2 Σ_ij f_i O(h_i, d_j) + data_self_overlap.
class DoubleAlignmentTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "double_alignment"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override {
    double total = scene.inputs().data_self_overlap;
    for (bool hand : {true, false}) {
      const DoubleModel m = doubleModel(scene, hand);
      const DataMixture* data = hand ? scene.inputs().hand_data : scene.inputs().object_data;
      for (std::size_t i = 0; i < m.mean.size(); ++i) {
        Eigen::Vector3d g = Eigen::Vector3d::Zero();
        for (std::size_t j = 0; j < m.mean.size(); ++j) {
          const Eigen::Vector3d d = m.mean[j] - m.mean[i];
          const double o =
              m.weight[i] * m.weight[j] * overlap(d.squaredNorm(), m.sigma2[i], m.sigma2[j]);
          total += o;
          g += 2.0 * o * d / (m.sigma2[i] + m.sigma2[j]);  // each pair appears twice
        }
        for (int j = 0; data != nullptr && j < data->size(); ++j) {
          const Eigen::Vector3d d =
              Eigen::Vector3d(data->x()[j], data->y()[j], data->z()[j]) - m.mean[i];
          const double s2 = double(data->sigma()[j]) * data->sigma()[j];
          const double o = m.weight[i] * overlap(d.squaredNorm(), m.sigma2[i], s2);
          total -= 2.0 * o;
          g -= 2.0 * o * d / (m.sigma2[i] + s2);
        }
        if (gradient != nullptr) {
          double* out = meanGradient(gradient, hand, int(i));
          for (int k = 0; k < 3; ++k) out[k] += weight * g[k];
        }
      }
    }
    return total;
  }
};

// E_s, Eq. (6)–(7), r_max = 300 mm.
class DoubleSemanticTerm final : public EnergyTerm {
 public:
  const char* name() const override { return "double_semantic"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override {
    constexpr double kRMax = 300.0;
    double total = 0;
    for (bool hand : {true, false}) {
      const DoubleModel m = doubleModel(scene, hand);
      const DataMixture* data = hand ? scene.inputs().hand_data : scene.inputs().object_data;
      for (std::size_t i = 0; i < m.mean.size() && data != nullptr; ++i) {
        const bool hand_part = m.label[i] >= std::uint8_t(PartLabel::kPalm) &&
                               m.label[i] <= std::uint8_t(PartLabel::kLittle);
        Eigen::Vector3d g = Eigen::Vector3d::Zero();
        for (int j = 0; j < data->size(); ++j) {
          const std::uint8_t l = data->label()[j];
          if (!(l == m.label[i] || (hand_part && l == kDataLabelHand))) continue;
          const Eigen::Vector3d d =
              m.mean[i] - Eigen::Vector3d(data->x()[j], data->y()[j], data->z()[j]);
          const double r = d.norm();
          if (r > kRMax) continue;
          const double p = data->probability()[j];
          total += (1.0 - r / kRMax) * p * r * r;
          g += p * (2.0 - 3.0 * r / kRMax) * d;
        }
        if (gradient != nullptr) {
          double* out = meanGradient(gradient, hand, int(i));
          for (int k = 0; k < 3; ++k) out[k] += weight * g[k];
        }
      }
    }
    return total;
  }
};

TEST(DoubleTerms, PassTheDefaultGradientCheckAtTolerance1e5) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  // The default steps 1e-3 mm, 1e-5 rad: truncation ~h²/6s < 1e-7. Floor 1e-4 of the largest
  // component: E includes data_self_overlap (~1e6 mm³), whose double rounding (~1e-10) over
  // 2h = 2e-5 rad is ~1e-5 absolute, the size of the smallest components.
  GradientCheckOptions options;
  options.tolerance = 1e-5;
  options.absolute_floor_fraction = 1e-4;
  DoubleAlignmentTerm alignment;
  DoubleSemanticTerm semantic;
  for (EnergyTerm* term : std::initializer_list<EnergyTerm*>{&alignment, &semantic}) {
    for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
      const auto& list = scenesOf(kind);
      double worst = 0, worst_scale = 0;
      int states = 0;
      for (std::size_t si = 0; si < list.size(); ++si) {
        for (int k = 0; k < kStatesPerScene; ++k) {
          const EnergyState state = randomState(*list[si], stateSeed(kind, si, k));
          Expected<GradientCheckReport> report =
              checkGradient(*term, stateInputs(*list[si], state), state.pose, options);
          ASSERT_TRUE(report.ok()) << report.status().toString();
          EXPECT_TRUE(report->passed)
              << term->name() << " on " << list[si]->name << " state " << k << "\n"
              << report->summary();
          worst = std::max(worst, report->max_relative_error);
          worst_scale = std::max(worst_scale, scaleRelativeError(*report));
          ++states;
        }
      }
      EXPECT_GE(states, 20);
      std::printf(
          "[gradient] %-16s double    %-8s %2d states  worst rel %.2e (tol 1e-05, "
          "default steps), worst |Δ|/max|g| %.2e\n",
          term->name(), kindName(kind), states, worst, worst_scale);
    }
  }
}

// The library's E_a and E_s against the double ones at the same poses: the values and
// gradients differ only by what rounding the posed means to float explains.
TEST(DoubleTerms, ProductionEqualsDouble) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  DoubleAlignmentTerm double_alignment;
  DoubleSemanticTerm double_semantic;
  for (EnergyPrecision p : {EnergyPrecision::kReference, EnergyPrecision::kFast}) {
    for (const char* name : {"alignment", "semantic"}) {
      std::unique_ptr<EnergyTerm> term = makeTerm(name, p);
      EnergyTerm& exact = std::string(name) == "alignment"
                              ? static_cast<EnergyTerm&>(double_alignment)
                              : double_semantic;
      double worst_value = 0, worst_gradient = 0;
      for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
        const auto& list = scenesOf(kind);
        for (std::size_t si = 0; si < list.size(); ++si) {
          for (int k = 0; k < kStatesPerScene; ++k) {
            const EnergyState state = randomState(*list[si], stateSeed(kind, si, k));
            const EnergyInputs inputs = stateInputs(*list[si], state);
            double v = 0, ve = 0;
            std::array<double, kSceneNumParams> g{}, ge{};
            ASSERT_TRUE(term->evaluate(inputs, state.pose, &v, g.data()).ok());
            ASSERT_TRUE(exact.evaluate(inputs, state.pose, &ve, ge.data()).ok());
            double largest = 0, diff = 0;
            for (int i = 0; i < kSceneNumParams; ++i) {
              largest = std::max(largest, std::abs(ge[std::size_t(i)]));
              diff = std::max(diff, std::abs(g[std::size_t(i)] - ge[std::size_t(i)]));
            }
            const double value_rel = std::abs(v - ve) / std::abs(ve);
            EXPECT_LE(value_rel, 1e-6)
                << name << " " << precisionName(p) << " on " << list[si]->name << " state " << k;
            EXPECT_LE(diff / largest, 1e-5)
                << name << " " << precisionName(p) << " on " << list[si]->name << " state " << k;
            worst_value = std::max(worst_value, value_rel);
            worst_gradient = std::max(worst_gradient, diff / largest);
          }
        }
      }
      std::printf(
          "[gradient] %-12s %-9s vs double, 42 states: value rel %.1e, gradient "
          "max|Δ|/max|g| %.1e\n",
          name, precisionName(p), worst_value, worst_gradient);
    }
  }
}

// The library's kReference E_a and E_s under the checker's defaults and tolerance 1e-5, as the
// double terms pass it.
TEST(DoubleTerms, ReferenceTermsPassTheDefaultCheck) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  GradientCheckOptions options;  // as PassTheDefaultGradientCheckAtTolerance1e5
  options.tolerance = 1e-5;
  options.absolute_floor_fraction = 1e-4;
  for (const char* name : {"alignment", "semantic", "align", "label", "val"}) {
    std::unique_ptr<EnergyTerm> term = makeTerm(name, EnergyPrecision::kReference);
    for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
      const auto& list = scenesOf(kind);
      double worst = 0;
      for (std::size_t si = 0; si < list.size(); ++si) {
        for (int k = 0; k < kStatesPerScene; ++k) {
          const EnergyState state = randomState(*list[si], stateSeed(kind, si, k));
          auto report = checkGradient(*term, stateInputs(*list[si], state), state.pose, options);
          ASSERT_TRUE(report.ok());
          EXPECT_TRUE(report->passed) << name << " on " << list[si]->name << " state " << k;
          worst = std::max(worst, report->max_relative_error);
        }
      }
      std::printf("[gradient] %-12s reference %-8s default check: worst rel %.2e\n", name,
                  kindName(kind), worst);
    }
  }
}

// ---- The checker must be able to fail ----

// E = Σ over the hand Gaussians of |μ_g − c|²; its gradient w.r.t. μ_g is 2 (μ_g − c). The
// variants below get it wrong in one place each.
class TestTerm final : public EnergyTerm {
 public:
  enum class Fault { kNone, kScaledX, kMissingIndexTip, kSpuriousObjectRotation };
  explicit TestTerm(Fault fault) : fault_(fault) {}
  const char* name() const override { return "test_term"; }
  double accumulate(const internal::PosedScene& scene, double weight,
                    internal::SceneGradient* gradient) override {
    const Eigen::Vector3d c(10.0, -20.0, 400.0);
    const int index_tip = scene.handModel().fingertipGaussian(HandFinger::kIndex);
    double total = 0;
    for (int g = 0; g < kHandNumGaussians; ++g) {
      const Eigen::Vector3d d = scene.hand().gaussians[std::size_t(g)].mean - c;
      total += d.squaredNorm();
      if (gradient == nullptr) continue;
      if (fault_ == Fault::kMissingIndexTip && g == index_tip) continue;
      double* m = gradient->handMean(g);
      for (int k = 0; k < 3; ++k)
        m[k] += weight * 2.0 * d[k] * (fault_ == Fault::kScaledX && k == 0 ? 1.01 : 1.0);
    }
    if (gradient != nullptr && fault_ == Fault::kSpuriousObjectRotation)
      gradient->params()[kSceneObjectOffset + 5] += weight * 1.0;
    return total;
  }

 private:
  Fault fault_;
};

TEST(GradientChecker, PassesACorrectTermAndFailsWrongOnes) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  const EnergyScene& scene = *scenes().random[0];
  const EnergyState state = randomState(scene, 5);
  const EnergyInputs inputs = stateInputs(scene, state);

  TestTerm right(TestTerm::Fault::kNone);
  Expected<GradientCheckReport> report = checkGradient(right, inputs, state.pose);
  ASSERT_TRUE(report.ok()) << report.status().toString();
  EXPECT_TRUE(report->passed) << report->summary();
  std::cout << "[gradient] correct test term: worst rel " << report->max_relative_error << "\n";

  TestTerm scaled(TestTerm::Fault::kScaledX);
  report = checkGradient(scaled, inputs, state.pose);
  ASSERT_TRUE(report.ok());
  EXPECT_FALSE(report->passed) << report->summary();
  // A 1 % error in ∂E/∂x shows in full in the hand's x translation.
  EXPECT_NEAR(report->entries[0].relative_error, 0.01, 0.005) << report->summary();

  TestTerm missing(TestTerm::Fault::kMissingIndexTip);
  report = checkGradient(missing, inputs, state.pose);
  ASSERT_TRUE(report.ok());
  EXPECT_FALSE(report->passed) << report->summary();
  const int dip = dofIndex(HandDof::kIndexDipFlexion);
  EXPECT_GT(report->entries[std::size_t(dip)].relative_error, 1e-2) << report->summary();
  // Joints that do not move the index tip are unaffected.
  const int little = dofIndex(HandDof::kLittlePipFlexion);
  EXPECT_LT(report->entries[std::size_t(little)].relative_error, 1e-4) << report->summary();
  EXPECT_NE(report->summary().find("FAILED"), std::string::npos);

  TestTerm spurious(TestTerm::Fault::kSpuriousObjectRotation);
  report = checkGradient(spurious, inputs, state.pose);
  ASSERT_TRUE(report.ok());
  EXPECT_FALSE(report->passed);
  EXPECT_EQ(report->worst_parameter, kSceneObjectOffset + 5) << report->summary();
  EXPECT_STREQ(sceneParamName(report->worst_parameter), "object.rotation_z");
}

// ---- 2. The value-only path equals the value of the value-and-gradient path ----

TEST(EnergyPaths, ValueOnlyEqualsValueWithGradient) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  for (EnergyPrecision p : {EnergyPrecision::kReference, EnergyPrecision::kFast}) {
    for (const char* name : kTermNames) {
      std::unique_ptr<EnergyTerm> term = makeTerm(name, p);
      ASSERT_NE(term, nullptr);
      double worst = 0;
      int bitwise = 0, count = 0;
      for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
        const auto& list = scenesOf(kind);
        for (std::size_t si = 0; si < list.size(); ++si) {
          for (int k = 0; k < kStatesPerScene; ++k) {
            const EnergyState state = randomState(*list[si], stateSeed(kind, si, k));
            const EnergyInputs inputs = stateInputs(*list[si], state);
            double with_gradient = 0, value_only = 0;
            std::array<double, kSceneNumParams> g{};
            ASSERT_TRUE(term->evaluate(inputs, state.pose, &with_gradient, g.data()).ok());
            ASSERT_TRUE(term->evaluate(inputs, state.pose, &value_only, nullptr).ok());
            const double rel =
                std::abs(value_only - with_gradient) / std::max(std::abs(with_gradient), 1e-300);
            EXPECT_LE(rel, 1e-12) << name << " on " << list[si]->name << ": " << value_only
                                  << " vs " << with_gradient;
            worst = std::max(worst, rel);
            bitwise += value_only == with_gradient;
            ++count;
          }
        }
      }
      std::printf("[paths] %-12s %-9s value-only vs with-gradient: worst rel %.1e, %d/%d equal\n",
                  name, precisionName(p), worst, bitwise, count);
    }
  }
}

// ---- 3. A step along −g lowers the energy ----

TEST(EnergyPaths, StepAlongNegativeGradientLowersEnergy) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  for (EnergyPrecision p : {EnergyPrecision::kReference, EnergyPrecision::kFast}) {
    for (const char* name : kTermNames) {
      std::unique_ptr<EnergyTerm> term = makeTerm(name, p);
      ASSERT_NE(term, nullptr);
      double worst_ratio = 1e300, best_ratio = 0;
      int steps = 0;
      for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
        const auto& list = scenesOf(kind);
        for (std::size_t si = 0; si < list.size(); ++si) {
          for (int k = 0; k < kStatesPerScene; ++k) {
            const EnergyState state = randomState(*list[si], stateSeed(kind, si, k));
            const EnergyInputs inputs = stateInputs(*list[si], state);
            double e0 = 0, e1 = 0;
            std::array<double, kSceneNumParams> g{};
            ASSERT_TRUE(term->evaluate(inputs, state.pose, &e0, g.data()).ok());
            double norm = 0;
            for (double v : g) norm += v * v;
            norm = std::sqrt(norm);
            if (norm == 0) continue;
            // A step of length kStep (mixed mm / rad): the first-order decrease kStep·|g|
            // dominates the second-order term for every term here (see the printed ratios).
            constexpr double kStep = 1e-3;
            std::array<double, kSceneNumParams> delta{};
            for (int i = 0; i < kSceneNumParams; ++i)
              delta[std::size_t(i)] = -kStep * g[std::size_t(i)] / norm;
            ScenePose moved = state.pose;
            ASSERT_TRUE(moved.applyIncrement(delta.data()).ok());
            ASSERT_TRUE(term->evaluate(inputs, moved, &e1, nullptr).ok());
            EXPECT_LT(e1, e0) << name << " " << precisionName(p) << " on " << list[si]->name
                              << " state " << k;
            // The decrease against its first-order prediction.
            const double ratio = (e0 - e1) / (kStep * norm);
            EXPECT_GT(ratio, 0.5) << name << " on " << list[si]->name << " state " << k;
            EXPECT_LT(ratio, 1.5) << name << " on " << list[si]->name << " state " << k;
            worst_ratio = std::min(worst_ratio, ratio);
            best_ratio = std::max(best_ratio, ratio);
            ++steps;
          }
        }
      }
      EXPECT_GE(steps, 40) << name;
      std::printf("[descent] %-12s %-9s %2d steps: decrease / (h|g|) in [%.4f, %.4f]\n", name,
                  precisionName(p), steps, worst_ratio, best_ratio);
    }
  }
}

// ---- 4. kFast against kReference ----

TEST(EnergyPrecisions, FastAgreesWithReference) {
  ASSERT_TRUE(scenes().error.empty()) << scenes().error;
  for (const char* name : {"alignment", "semantic", "coverage", "align", "label", "val"}) {
    std::unique_ptr<EnergyTerm> fast = makeTerm(name, EnergyPrecision::kFast);
    std::unique_ptr<EnergyTerm> reference = makeTerm(name, EnergyPrecision::kReference);
    ASSERT_NE(fast, nullptr);
    ASSERT_NE(reference, nullptr);
    double worst_value = 0, worst_gradient = 0;
    for (SceneKind kind : {SceneKind::kRendered, SceneKind::kRandom}) {
      const auto& list = scenesOf(kind);
      for (std::size_t si = 0; si < list.size(); ++si) {
        for (int k = 0; k < kStatesPerScene; ++k) {
          const EnergyState state = randomState(*list[si], stateSeed(kind, si, k));
          const EnergyInputs inputs = stateInputs(*list[si], state);
          double vf = 0, vr = 0;
          std::array<double, kSceneNumParams> gf{}, gr{};
          ASSERT_TRUE(fast->evaluate(inputs, state.pose, &vf, gf.data()).ok());
          ASSERT_TRUE(reference->evaluate(inputs, state.pose, &vr, gr.data()).ok());
          const double value_rel = std::abs(vf - vr) / std::abs(vr);
          double norm = 0, diff = 0;
          for (int i = 0; i < kSceneNumParams; ++i) {
            norm += gr[std::size_t(i)] * gr[std::size_t(i)];
            diff = std::max(diff, std::abs(gf[std::size_t(i)] - gr[std::size_t(i)]));
          }
          const double gradient_rel = diff / std::sqrt(norm);
          EXPECT_LE(value_rel, 1e-5)
              << name << " on " << list[si]->name << ": " << vf << " vs " << vr;
          EXPECT_LE(gradient_rel, 1e-4) << name << " on " << list[si]->name << " state " << k;
          worst_value = std::max(worst_value, value_rel);
          worst_gradient = std::max(worst_gradient, gradient_rel);
        }
      }
    }
    std::printf("[precision] %-9s fast vs reference: value rel %.1e, gradient max|Δ|/|g| %.1e\n",
                name, worst_value, worst_gradient);
  }
}

}  // namespace
}  // namespace hotrack::energy_test

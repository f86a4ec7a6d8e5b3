// E_d, the data-coverage term (DataCoverageTerm): zero for data inside the model, bounded for an
// outlier, growing as the hand leaves its data, its options checked; and the object's own β
// of E_a (EnergyOptions::object_self_overlap_weight). Its gradient is checked against central
// differences with every other term's in energy_gradient_test.cc.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "energy/energy_test_scenes.h"
#include "energy/terms.h"
#include "hotrack/energy.h"

namespace hotrack::energy_test {
namespace {

// Hand data Gaussians (σ 2 mm, unclassified) at the given centres.
void fillMixture(const std::vector<Eigen::Vector3d>& centres, DataMixture* out) {
  out->clear();
  out->reserve(int(centres.size()));
  for (const Eigen::Vector3d& c : centres)
    out->push(float(c.x()), float(c.y()), float(c.z()), 2.0f, kDataLabelHand, 1.0f, 0, 0, 1, 1);
  out->finish();
}

class CoverageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = randomScene(21);
    ASSERT_TRUE(s.ok()) << s.status().toString();
    scene_ = std::move(*s);
    HandKinematics kin;
    ASSERT_TRUE(scene_->hand_model.evaluate(scene_->truth.hand, &kin, false).ok());
    // One data Gaussian at each posed hand Gaussian's centre: everything is explained.
    for (const IsotropicGaussian& g : kin.gaussians) centres_.push_back(g.mean);
    fillMixture(centres_, &inside_);
    far_ = kin.gaussians[0].mean + Eigen::Vector3d(0, 0, 2000);
  }

  EnergyInputs inputsWith(const DataMixture* hand_data) const {
    EnergyInputs in = scene_->inputs();
    in.hand_data = hand_data;
    return in;
  }

  double value(const DataMixture* hand_data, const ScenePose& pose,
               const EnergyOptions& options = {}, std::array<double, kSceneNumParams>* g = nullptr) {
    DataCoverageTerm term(options);
    double v = -1;
    const Status s = term.evaluate(inputsWith(hand_data), pose, &v, g ? g->data() : nullptr);
    EXPECT_TRUE(s.ok()) << s.toString();
    return v;
  }

  std::unique_ptr<EnergyScene> scene_;
  std::vector<Eigen::Vector3d> centres_;
  DataMixture inside_;
  Eigen::Vector3d far_;
};

TEST_F(CoverageTest, ZeroWhenEveryDataGaussianIsInsideTheModel) {
  std::array<double, kSceneNumParams> g{};
  g.fill(1.0);
  EXPECT_EQ(value(&inside_, scene_->truth, {}, &g), 0.0);
  for (double x : g) EXPECT_EQ(x, 0.0);
}

TEST_F(CoverageTest, AnOutlierCostsAtMostCSquaredOverN) {
  std::vector<Eigen::Vector3d> centres = centres_;
  centres.push_back(far_);
  DataMixture with_outlier;
  fillMixture(centres, &with_outlier);
  EnergyOptions options;
  const double c = options.coverage_outlier_mm;
  const int n = with_outlier.size();
  std::array<double, kSceneNumParams> g{};
  const double e = value(&with_outlier, scene_->truth, options, &g);
  // ρ(s) = c² s² / (s² + c²) with s ≈ 2 m: within 0.1 % of c², and no more.
  EXPECT_LE(e, c * c / n);
  EXPECT_GT(e, 0.999 * c * c / n);
  double norm = 0;
  for (double x : g) norm += x * x;
  EXPECT_LT(std::sqrt(norm), 1e-3);  // ∂ρ/∂s ≈ 2c⁴/s³: a far pixel does not drag the hand
}

TEST_F(CoverageTest, GrowsAsTheHandLeavesItsData) {
  // Within the smallest σ (6.5 mm) every data Gaussian is still inside its own Gaussian: free.
  ScenePose near = scene_->truth;
  near.hand.translation.x() += 5.0;
  EXPECT_EQ(value(&inside_, near), 0.0);
  double last = 0;
  for (double shift : {15.0, 30.0, 60.0, 120.0}) {
    ScenePose moved = scene_->truth;
    moved.hand.translation.x() += shift;
    const double e = value(&inside_, moved);
    EXPECT_GT(e, last) << shift << " mm";
    last = e;
  }
}

TEST_F(CoverageTest, ASofterMinimumCostsLess) {
  // The soft minimum lies below the hard one by up to τ log 30: a larger τ forgives more.
  ScenePose moved = scene_->truth;
  moved.hand.translation.y() += 15.0;
  EnergyOptions sharp, soft;
  sharp.coverage_softness_mm = 0.5;
  soft.coverage_softness_mm = 5.0;
  EXPECT_GT(value(&inside_, moved, sharp), value(&inside_, moved, soft));
}

TEST(CoverageOptions, BadValuesNameTheirField) {
  EnergyOptions o;
  o.coverage_softness_mm = 0;
  EXPECT_NE(o.validate().message().find("energy.coverage_softness_mm"), std::string::npos);
  o = EnergyOptions();
  o.coverage_outlier_mm = std::nan("");
  EXPECT_NE(o.validate().message().find("energy.coverage_outlier_mm"), std::string::npos);
  o = EnergyOptions();
  o.object_self_overlap_weight = 1.5;
  EXPECT_NE(o.validate().message().find("energy.object_self_overlap_weight"), std::string::npos);
  EnergyWeights w;
  w.coverage = -1;
  EXPECT_NE(w.validate().message().find("weights.coverage"), std::string::npos);
  auto e = CombinedEnergy::create(EnergyKind::kAlign, EnergyWeights{}, o);
  EXPECT_FALSE(e.ok());
}

TEST(ObjectSelfOverlap, HasItsOwnBetaAndNoGradient) {
  auto s = randomScene(22);
  ASSERT_TRUE(s.ok()) << s.status().toString();
  const EnergyInputs in = (*s)->inputs();
  auto eval = [&](double beta, double beta_object, std::array<double, kSceneNumParams>* g) {
    EnergyOptions o;
    o.self_overlap_weight = beta;
    o.object_self_overlap_weight = beta_object;
    AlignmentTerm term(o);
    double v = 0;
    EXPECT_TRUE(term.evaluate(in, (*s)->truth, &v, g->data()).ok());
    return v;
  };
  std::array<double, kSceneNumParams> g_same{}, g_default{}, g0{}, g1{};
  EXPECT_EQ(eval(0.6, -1.0, &g_default), eval(0.6, 0.6, &g_same));
  EXPECT_EQ(g_default, g_same);
  const double e0 = eval(0.6, 0.0, &g0);
  const double e1 = eval(0.6, 1.0, &g1);
  EXPECT_GT(e1, e0);  // the object's ∫M_o² > 0 now counts
  // The hand's β stays: the hand's part of the gradient is unchanged, and the object's part
  // has none.
  for (int k = 0; k < kSceneNumParams; ++k) EXPECT_DOUBLE_EQ(g0[std::size_t(k)], g1[std::size_t(k)]);
}

}  // namespace
}  // namespace hotrack::energy_test

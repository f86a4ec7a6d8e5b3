// The energy terms' values checked by hand: E_a's closed form against a numeric integral, its
// sign conventions (>= 0, and 0 when the data are the model), E_p, E_t, E_c, E_o and E_s on
// constructed cases; the touch set's hysteresis; and no heap allocation per evaluation in the
// steady state (this executable replaces the global operator new to count allocations).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "energy/energy_test_scenes.h"
#include "energy/posed_scene.h"
#include "energy/reference_kernels.h"
#include "energy/terms.h"
#include "energy/touch_set.h"
#include "hotrack/gradient_check.h"
#include "support/allocation_counter.h"

namespace hotrack::energy_test {
namespace {

constexpr double kPi = 3.14159265358979323846;

long allocationsDuring(const std::function<void()>& work) {
  const long before = hotrack_test::allocationCount();
  work();
  return hotrack_test::allocationCount() - before;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Eq. 5 as written (the closed forms below are the paper's).
EnergyOptions withPrecision(EnergyPrecision p) {
  EnergyOptions o = EnergyOptions::paper();
  o.precision = p;
  return o;
}

const char* precisionName(EnergyPrecision p) {
  return p == EnergyPrecision::kFast ? "fast" : "reference";
}

double value(EnergyTerm& term, const EnergyInputs& inputs, const ScenePose& pose,
             double* gradient = nullptr) {
  double v = std::nan("");
  const Status s = term.evaluate(inputs, pose, &v, gradient);
  EXPECT_TRUE(s.ok()) << s.toString();
  return v;
}

// O_ij written out (pair_kernels.h): ∫ of the product of two unnormalised Gaussians.
double overlapByHand(double d2, double sa2, double sb2) {
  const double s = sa2 + sb2;
  return std::pow(2.0 * kPi * sa2 * sb2 / s, 1.5) * std::exp(-d2 / (2.0 * s));
}

ScenePose restPose() {
  ScenePose p;
  p.hand.translation = Eigen::Vector3d(0, 0, 400);
  p.hand.angles[std::size_t(angleIndex(HandDof::kIndexPipFlexion))] = 0.4;
  p.object.translation = Eigen::Vector3d(30, 40, 420);
  return p;
}

// ---- E_a: closed form, sign conventions ----

// One model Gaussian (f = 1 on the index tip, 0 on the others) and one data Gaussian 7 mm away:
// E_a = O_mm − 2 O_md + O_dd by the formula, and by a 1 mm Riemann sum of ∫ (M_d − M_h)².
TEST(AlignmentTerm, OnePairEqualsClosedFormAndNumericIntegral) {
  const HandModel model;
  const ScenePose pose = restPose();
  HandKinematics kin;
  ASSERT_TRUE(model.evaluate(pose.hand, &kin, false).ok());
  const int g = model.fingertipGaussian(HandFinger::kIndex);
  const Eigen::Vector3d mu = kin.gaussians[std::size_t(g)].mean;
  const double sm = kin.gaussians[std::size_t(g)].sigma;
  const double sd = 4.0;
  const Eigen::Vector3d offset(3.0, -6.0, 2.0);  // |offset| = 7 mm
  // The data Gaussian sits at the float position the kernels see.
  const Eigen::Vector3d mu_f(float(mu.x()), float(mu.y()), float(mu.z()));
  const Eigen::Vector3d nu(float(mu.x() + offset.x()), float(mu.y() + offset.y()),
                           float(mu.z() + offset.z()));
  DataMixture data;
  data.reserve(1);
  data.push(float(nu.x()), float(nu.y()), float(nu.z()), float(sd), kDataLabelHand, 1, 0, 0, 1, 1);
  data.finish();
  std::array<float, kHandNumGaussians> f{};
  f[std::size_t(g)] = 1.0f;

  const double d2 = (nu - mu_f).squaredNorm();
  const double o_mm = overlapByHand(0, sm * sm, sm * sm);
  const double o_md = overlapByHand(d2, sm * sm, sd * sd);
  const double o_dd = overlapByHand(0, sd * sd, sd * sd);
  const double closed = o_mm - 2 * o_md + o_dd;
  // ∫ M² of one Gaussian is (π σ²)^{3/2}.
  EXPECT_NEAR(o_mm, std::pow(kPi * sm * sm, 1.5), 1e-9 * o_mm);

  // Riemann sum on a 1 mm grid centred between the two, ±(6 σ_max + 7) mm.
  const Eigen::Vector3d centre = 0.5 * (mu_f + nu);
  const int half = int(std::ceil(6 * std::max(sm, sd) + 7));
  double riemann = 0;
  for (int i = -half; i <= half; ++i)
    for (int j = -half; j <= half; ++j)
      for (int k = -half; k <= half; ++k) {
        const Eigen::Vector3d x = centre + Eigen::Vector3d(i, j, k);
        const double m = std::exp(-(x - mu_f).squaredNorm() / (2 * sm * sm));
        const double dd = std::exp(-(x - nu).squaredNorm() / (2 * sd * sd));
        riemann += (dd - m) * (dd - m);
      }
  EXPECT_NEAR(closed, riemann, 1e-3 * riemann);
  std::printf("[by hand] E_a one pair: closed form %.9g, Riemann sum %.9g (rel %.1e)\n", closed,
              riemann, std::abs(closed - riemann) / riemann);

  for (EnergyPrecision p : {EnergyPrecision::kReference, EnergyPrecision::kFast}) {
    AlignmentTerm term(withPrecision(p));
    EnergyInputs in;
    in.hand_model = &model;
    in.hand_data = &data;
    in.hand_visibility = f.data();
    in.previous = in.before_previous = pose;
    in.data_self_overlap = o_dd;
    EXPECT_NEAR(value(term, in, pose), closed, 1e-5 * closed) << precisionName(p);
    // dataSelfOverlap is the data–data part.
    EXPECT_NEAR(dataSelfOverlap(&data, nullptr), o_dd, 1e-5 * o_dd);
    // Without data: the model's own ∫ M_h² = (π σ²)^{3/2} (f² = 1).
    in.hand_data = nullptr;
    in.data_self_overlap = 0;
    EXPECT_NEAR(value(term, in, pose), o_mm, 1e-5 * o_mm) << precisionName(p);
    // f = 0.5 scales the model: E_a = 0.25 O_mm.
    f[std::size_t(g)] = 0.5f;
    EXPECT_NEAR(value(term, in, pose), 0.25 * o_mm, 1e-5 * o_mm) << precisionName(p);
    f[std::size_t(g)] = 1.0f;
  }
}

// The data mixture is the posed model itself (f = 1): E_a = ∫ (M − M)² = 0 and its gradient
// vanishes; a wrong sign anywhere in the data–model or model–model parts would break both.
TEST(AlignmentTerm, ZeroWhenDataEqualModel) {
  Expected<ObjectModel> object =
      ObjectModel::fromShape(ObjectShapeSpec{ObjectShape::kBox, Eigen::Vector3d(40, 60, 90)}, [] {
        ObjectFitOptions o;
        o.n_gaussians = 16;
        return o;
      }());
  ASSERT_TRUE(object.ok()) << object.status().toString();
  const HandModel model;
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    ScenePose pose = perturbed(restPose(), rng, 20, 0.5, 0.4);
    HandKinematics kin;
    ASSERT_TRUE(model.evaluate(pose.hand, &kin, false).ok());
    const std::vector<IsotropicGaussian> placed = object->gaussiansInCamera(pose.object);
    DataMixture hand_data, object_data;
    hand_data.reserve(kHandNumGaussians);
    for (int g = 0; g < kHandNumGaussians; ++g) {
      const IsotropicGaussian& h = kin.gaussians[std::size_t(g)];
      hand_data.push(float(h.mean.x()), float(h.mean.y()), float(h.mean.z()), float(h.sigma),
                     std::uint8_t(model.gaussian(g).part), 1, 0, 0, 1, 1);
    }
    hand_data.finish();
    object_data.reserve(int(placed.size()));
    for (const IsotropicGaussian& o : placed)
      object_data.push(float(o.mean.x()), float(o.mean.y()), float(o.mean.z()), float(o.sigma),
                       std::uint8_t(PartLabel::kObject), 1, 0, 0, 1, 1);
    object_data.finish();

    for (EnergyPrecision p : {EnergyPrecision::kReference, EnergyPrecision::kFast}) {
      EnergyInputs in;
      in.hand_model = &model;
      in.object_model = &*object;
      in.hand_data = &hand_data;
      in.object_data = &object_data;
      in.previous = in.before_previous = pose;
      // The data–data part in the same precision as the term.
      double self = 0;
      if (p == EnergyPrecision::kFast) {
        self = dataSelfOverlap(&hand_data, &object_data);
      } else {
        for (const DataMixture* m : {&hand_data, &object_data}) {
          const internal::GaussianArrays a = internal::dataArrays(m);
          std::vector<double> rows(std::size_t(a.count));
          internal::overlapRowsReference(a, a, rows.data(), nullptr);
          for (double r : rows) self += r;
        }
      }
      in.data_self_overlap = self;
      AlignmentTerm term(withPrecision(p));
      std::array<double, kSceneNumParams> g{};
      const double e = value(term, in, pose, g.data());
      // The model–model part alone and its gradient, for scale.
      EnergyInputs model_only = in;
      model_only.hand_data = model_only.object_data = nullptr;
      model_only.data_self_overlap = 0;
      std::array<double, kSceneNumParams> g_model{};
      const double e_model = value(term, model_only, pose, g_model.data());
      EXPECT_NEAR(self, e_model, 1e-5 * e_model);
      // Float sums (kFast) against double sums of the same float inputs.
      const double tol = (p == EnergyPrecision::kFast ? 1e-6 : 1e-9) * e_model;
      EXPECT_LE(std::abs(e), tol) << precisionName(p) << " trial " << trial;
      double g_max = 0, g_model_max = 0;
      for (int i = 0; i < kSceneNumParams; ++i) {
        g_max = std::max(g_max, std::abs(g[std::size_t(i)]));
        g_model_max = std::max(g_model_max, std::abs(g_model[std::size_t(i)]));
      }
      EXPECT_LE(g_max, 2e-5 * g_model_max) << precisionName(p) << " trial " << trial;
      // 1 mm away the energy is positive.
      ScenePose moved = pose;
      std::array<double, kSceneNumParams> delta{};
      delta[0] = 1.0;
      ASSERT_TRUE(moved.applyIncrement(delta.data()).ok());
      EXPECT_GT(value(term, in, moved), 5e-5 * e_model);
      if (trial == 0) {
        std::printf(
            "[by hand] E_a data = model, %s: E_a = %.3g of ∫M² = %.6g, max|g| %.2g of %.3g\n",
            precisionName(p), e, e_model, g_max, g_model_max);
      }
    }
  }
}

// E_a >= 0 when the data–data constant is included (it is the integral of a square).
TEST(AlignmentTerm, NonNegativeWithDataSelfOverlap) {
  std::vector<std::unique_ptr<EnergyScene>> list;
  auto rendered = renderedScene(BenchmarkSequence::kOcclusion, 6.0, false);
  ASSERT_TRUE(rendered.ok()) << rendered.status().toString();
  list.push_back(std::move(*rendered));
  for (std::uint64_t seed : {21u, 22u}) {
    auto random = randomScene(seed);
    ASSERT_TRUE(random.ok()) << random.status().toString();
    list.push_back(std::move(*random));
  }
  for (EnergyPrecision p : {EnergyPrecision::kReference, EnergyPrecision::kFast}) {
    AlignmentTerm term(withPrecision(p));
    double smallest = 1e300;
    for (const auto& scene : list) {
      for (int k = 0; k < 10; ++k) {
        const EnergyState state = randomState(*scene, 500 + std::uint64_t(k));
        const double e = value(term, stateInputs(*scene, state), state.pose);
        EXPECT_GE(e, 0.0) << scene->name << " state " << k;
        smallest = std::min(smallest, e / scene->data_self_overlap);
      }
      // At and near the true pose too, where E_a is smallest.
      EXPECT_GE(value(term, scene->inputs(), scene->truth), 0.0) << scene->name;
      std::mt19937_64 rng(8);
      for (int k = 0; k < 5; ++k) {
        const ScenePose near = perturbed(scene->truth, rng, 2.0, 0.02, 0.05);
        const double e = value(term, scene->inputs(), near);
        EXPECT_GE(e, 0.0) << scene->name << " near state " << k;
        smallest = std::min(smallest, e / scene->data_self_overlap);
      }
    }
    std::printf("[by hand] E_a >= 0 (%s): smallest E_a / data_self_overlap %.3f\n",
                precisionName(p), smallest);
  }
}

// ---- E_p ----

TEST(JointLimitTerm, ZeroWithinLimitsAndSquaredExcessOutside) {
  const HandModel model;
  EnergyInputs in;
  in.hand_model = &model;
  ScenePose pose = restPose();
  for (int i = 0; i < kHandNumAngles; ++i)
    pose.hand.angles[std::size_t(i)] = 0.5 * (model.limit(i).lower + model.limit(i).upper);
  in.previous = in.before_previous = pose;
  JointLimitTerm term;
  std::array<double, kSceneNumParams> g{};
  EXPECT_EQ(value(term, in, pose, g.data()), 0.0);
  for (double v : g) EXPECT_EQ(v, 0.0);
  // On the limits: still 0.
  pose.hand.angles[2] = model.limit(2).upper;
  pose.hand.angles[7] = model.limit(7).lower;
  EXPECT_EQ(value(term, in, pose), 0.0);
  // (x − l)² outside.
  pose.hand.angles[3] = model.limit(3).upper + 0.2;
  pose.hand.angles[10] = model.limit(10).lower - 0.1;
  EXPECT_NEAR(value(term, in, pose, g.data()), 0.04 + 0.01, 1e-15);
  for (int k = 0; k < kSceneNumParams; ++k) {
    const double expected = k == kHandNumGlobalDofs + 3    ? 0.4
                            : k == kHandNumGlobalDofs + 10 ? -0.2
                                                           : 0.0;
    EXPECT_NEAR(g[std::size_t(k)], expected, 1e-15) << sceneParamName(k);
  }
}

// ---- E_t ----

TEST(TemporalTerm, ZeroAtConstantVelocityAndSquaredResidualOtherwise) {
  const HandModel model;
  Expected<ObjectModel> object =
      ObjectModel::fromShape(ObjectShapeSpec{ObjectShape::kSphere, Eigen::Vector3d(50, 0, 0)}, [] {
        ObjectFitOptions o;
        o.n_gaussians = 4;
        return o;
      }());
  ASSERT_TRUE(object.ok());
  std::mt19937_64 rng(9);
  TemporalTerm term;
  for (int trial = 0; trial < 10; ++trial) {
    EnergyInputs in;
    in.hand_model = &model;
    in.object_model = &*object;
    in.before_previous = perturbed(restPose(), rng, 20, 0.3, 0.4);
    in.previous = perturbed(in.before_previous, rng, 20, 0.3, 0.4);
    const ScenePose& x0 = in.before_previous;
    const ScenePose& x1 = in.previous;
    ScenePose x = x1;
    x.hand.translation = 2 * x1.hand.translation - x0.hand.translation;
    x.hand.rotation = (x1.hand.rotation * x0.hand.rotation.transpose()) * x1.hand.rotation;
    for (int i = 0; i < kHandNumAngles; ++i) {
      const std::size_t a = std::size_t(i);
      x.hand.angles[a] = 2 * x1.hand.angles[a] - x0.hand.angles[a];
    }
    x.object.translation = 2 * x1.object.translation - x0.object.translation;
    x.object.rotation = (x1.object.rotation * x0.object.rotation.transpose()) * x1.object.rotation;
    std::array<double, kSceneNumParams> g{};
    EXPECT_LE(value(term, in, x, g.data()), 1e-20) << trial;
    for (int k = 0; k < kSceneNumParams; ++k) EXPECT_LE(std::abs(g[std::size_t(k)]), 1e-9);
    // Off the constant-velocity pose by known amounts: |r|² summed.
    x.hand.translation += Eigen::Vector3d(1, 2, 3);
    x.hand.angles[5] += 0.1;
    x.object.translation += Eigen::Vector3d(0, 0, -2);
    EXPECT_NEAR(value(term, in, x, g.data()), 14 + 0.01 + 4, 1e-9) << trial;
    EXPECT_NEAR(g[0], 2.0, 1e-9);
    EXPECT_NEAR(g[2], 6.0, 1e-9);
    EXPECT_NEAR(g[std::size_t(kHandNumGlobalDofs + 5)], 0.2, 1e-9);
    EXPECT_NEAR(g[std::size_t(kSceneObjectOffset + 2)], -4.0, 1e-9);
    // No object: its residual is left out.
    in.object_model = nullptr;
    EXPECT_NEAR(value(term, in, x), 14 + 0.01, 1e-9) << trial;
  }
  // Rotation alone: at rest (X_{t−2} = X_{t−1}), a turn by w gives |w|².
  EnergyInputs in;
  in.hand_model = &model;
  in.previous = in.before_previous = restPose();
  ScenePose x = in.previous;
  const Eigen::Vector3d w(0.05, -0.02, 0.1);
  x.hand.rotation =
      Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * in.previous.hand.rotation;
  EXPECT_NEAR(value(term, in, x), w.squaredNorm(), 1e-14);
}

// ---- E_c ----

TEST(ContactTerm, ZeroAtTargetDistanceAndQuarticOtherwise) {
  const HandModel model;
  Expected<ObjectModel> object =
      ObjectModel::fromShape(ObjectShapeSpec{ObjectShape::kBox, Eigen::Vector3d(40, 60, 90)}, [] {
        ObjectFitOptions o;
        o.n_gaussians = 8;
        return o;
      }());
  ASSERT_TRUE(object.ok());
  const ScenePose pose = restPose();
  HandKinematics kin;
  ASSERT_TRUE(model.evaluate(pose.hand, &kin, false).ok());
  const std::vector<IsotropicGaussian> placed = object->gaussiansInCamera(pose.object);
  const int k = model.fingertipGaussian(HandFinger::kIndex);
  const int k2 = model.fingertipGaussian(HandFinger::kThumb);
  const double d = (kin.gaussians[std::size_t(k)].mean - placed[3].mean).norm();
  const double d2 = (kin.gaussians[std::size_t(k2)].mean - placed[5].mean).norm();
  std::vector<TouchConstraint> touches = {{k, 3, d}};
  EnergyInputs in;
  in.hand_model = &model;
  in.object_model = &*object;
  in.previous = in.before_previous = pose;
  in.touches = touches.data();
  in.touch_count = 1;
  ContactTerm term;
  std::array<double, kSceneNumParams> g{};
  EXPECT_LE(value(term, in, pose, g.data()), 1e-12 * std::pow(d, 4));
  for (double v : g) EXPECT_LE(std::abs(v), 1e-9 * std::pow(d, 3));
  // Target 1 mm short and a second contact 5 mm short: Σ (d² − t²)².
  touches = {{k, 3, d - 1}, {k2, 5, d2 - 5}};
  in.touches = touches.data();
  in.touch_count = 2;
  const double expected =
      std::pow(d * d - (d - 1) * (d - 1), 2) + std::pow(d2 * d2 - (d2 - 5) * (d2 - 5), 2);
  EXPECT_NEAR(value(term, in, pose), expected, 1e-9 * expected);
  // No touches: 0.
  in.touches = nullptr;
  in.touch_count = 0;
  EXPECT_EQ(value(term, in, pose), 0.0);
}

// ---- E_o ----

TEST(OcclusionTerm, ZeroWhenVisibleOrUnmovedAndWeightedOtherwise) {
  const HandModel model;
  std::mt19937_64 rng(4);
  const ScenePose previous = perturbed(restPose(), rng, 20, 0.3, 0.3);
  ScenePose pose = perturbed(previous, rng, 20, 0.3, 0.3);
  std::array<float, kHandNumGaussians> f;
  f.fill(1.0f);
  EnergyInputs in;
  in.hand_model = &model;
  in.previous = in.before_previous = previous;
  OcclusionTerm term;
  // Null weights (all visible) and all-ones weights: 0.
  EXPECT_EQ(value(term, in, pose), 0.0);
  in.occlusion_weights = f.data();
  EXPECT_EQ(value(term, in, pose), 0.0);
  // The index tip a quarter visible, a palm Gaussian (no joint DOFs) hidden.
  const int tip = model.fingertipGaussian(HandFinger::kIndex);
  int palm = -1;
  for (int g = 0; g < kHandNumGaussians && palm < 0; ++g)
    if (model.gaussian(g).part == PartLabel::kPalm) palm = g;
  ASSERT_GE(palm, 0);
  EXPECT_EQ(model.gaussian(palm).dof_mask, 0u);
  f[std::size_t(tip)] = 0.25f;
  f[std::size_t(palm)] = 0.0f;
  double expected = 0;
  int dofs = 0;
  for (int j = kHandNumGlobalDofs; j < kHandNumDofs; ++j) {
    if (!model.gaussian(tip).movedBy(j)) continue;
    const double diff = pose.hand.angles[std::size_t(j - kHandNumGlobalDofs)] -
                        previous.hand.angles[std::size_t(j - kHandNumGlobalDofs)];
    expected += 0.75 * diff * diff;
    ++dofs;
  }
  EXPECT_EQ(dofs, 4);  // index MCP flexion and abduction, PIP, DIP
  std::array<double, kSceneNumParams> g{};
  EXPECT_NEAR(value(term, in, pose, g.data()), expected, 1e-14);
  EXPECT_NEAR(g[std::size_t(dofIndex(HandDof::kIndexDipFlexion))],
              1.5 * (pose.hand.angles[std::size_t(angleIndex(HandDof::kIndexDipFlexion))] -
                     previous.hand.angles[std::size_t(angleIndex(HandDof::kIndexDipFlexion))]),
              1e-14);
  for (int k = 0; k < kHandNumGlobalDofs; ++k) EXPECT_EQ(g[std::size_t(k)], 0.0);
  // The angles of the previous pose (global pose moved): 0.
  ScenePose same_angles = pose;
  same_angles.hand.angles = previous.hand.angles;
  EXPECT_EQ(value(term, in, same_angles), 0.0);
}

// ---- E_s ----

// Expected E_s of one data Gaussian against the posed hand, from the formula (Eq. 6–7).
double semanticByHand(const HandModel& model, const HandKinematics& kin, const Eigen::Vector3d& q,
                      std::uint8_t label, double p, double r_max) {
  double total = 0;
  for (int g = 0; g < kHandNumGaussians; ++g) {
    const auto part = std::uint8_t(model.gaussian(g).part);
    if (!(label == part || label == kDataLabelHand)) continue;
    const Eigen::Vector3d& m = kin.gaussians[std::size_t(g)].mean;
    const Eigen::Vector3d mf(float(m.x()), float(m.y()), float(m.z()));
    const double d = (mf - q).norm();
    if (d > r_max) continue;
    total += (1 - d / r_max) * p * d * d;
  }
  return total;
}

TEST(SemanticTerm, MatchesLabelsAndCutsOffBeyondRmax) {
  const HandModel model;
  Expected<ObjectModel> object =
      ObjectModel::fromShape(ObjectShapeSpec{ObjectShape::kBox, Eigen::Vector3d(40, 60, 90)}, [] {
        ObjectFitOptions o;
        o.n_gaussians = 8;
        return o;
      }());
  ASSERT_TRUE(object.ok());
  const ScenePose pose = restPose();
  HandKinematics kin;
  ASSERT_TRUE(model.evaluate(pose.hand, &kin, false).ok());
  const Eigen::Vector3d tip =
      kin.gaussians[std::size_t(model.fingertipGaussian(HandFinger::kIndex))].mean;
  const Eigen::Vector3d qd = tip + Eigen::Vector3d(5, -3, 8);
  const Eigen::Vector3d q(float(qd.x()), float(qd.y()), float(qd.z()));
  const float p = 0.8f;

  for (EnergyPrecision precision : {EnergyPrecision::kReference, EnergyPrecision::kFast}) {
    for (double r_max : {300.0, 60.0}) {
      EnergyOptions options = withPrecision(precision);
      options.semantic_cutoff_mm = r_max;
      SemanticTerm term(options);
      for (std::uint8_t label :
           {std::uint8_t(PartLabel::kIndex), std::uint8_t(PartLabel::kThumb), kDataLabelHand,
            std::uint8_t(PartLabel::kObject), std::uint8_t(PartLabel::kBackground)}) {
        DataMixture data;
        data.reserve(1);
        data.push(float(q.x()), float(q.y()), float(q.z()), 3.0f, label, p, 0, 0, 1, 1);
        data.finish();
        EnergyInputs in;
        in.hand_model = &model;
        in.object_model = &*object;  // with an object but no object data: no object part
        in.hand_data = &data;
        in.previous = in.before_previous = pose;
        const double expected = semanticByHand(model, kin, q, label, p, r_max);
        const double got = value(term, in, pose);
        EXPECT_NEAR(got, expected, 1e-5 * expected + 1e-9)
            << precisionName(precision) << " label " << int(label) << " r_max " << r_max;
        if (label == std::uint8_t(PartLabel::kObject) ||
            label == std::uint8_t(PartLabel::kBackground)) {
          EXPECT_EQ(got, 0.0);  // no hand Gaussian carries these labels
        }
      }
    }
    // The 60 mm cutoff leaves out part of the hand: fewer Gaussians than at 300 mm.
    int within60 = 0;
    for (int g = 0; g < kHandNumGaussians; ++g) {
      const double dist = (kin.gaussians[std::size_t(g)].mean - q).norm();
      EXPECT_GT(std::abs(dist - 60.0), 1e-3);  // not on the kink
      within60 += dist <= 60.0;
    }
    EXPECT_GT(within60, 0);
    EXPECT_LT(within60, kHandNumGaussians);

    // Beyond r_max from every hand Gaussian: nothing.
    DataMixture far;
    far.reserve(1);
    far.push(float(q.x()), float(q.y()), float(q.z() + 600), 3.0f, kDataLabelHand, 1, 0, 0, 1, 1);
    far.finish();
    EnergyInputs in;
    in.hand_model = &model;
    in.hand_data = &far;
    in.previous = in.before_previous = pose;
    SemanticTerm term(withPrecision(precision));
    EXPECT_EQ(value(term, in, pose), 0.0);

    // Object data against the object model: kObject matches every object Gaussian, kBackground
    // none; hand data never meet the object model.
    const std::vector<IsotropicGaussian> placed = object->gaussiansInCamera(pose.object);
    const Eigen::Vector3d qo = placed[0].mean + Eigen::Vector3d(2, 2, 2);
    for (std::uint8_t label :
         {std::uint8_t(PartLabel::kObject), std::uint8_t(PartLabel::kBackground)}) {
      DataMixture od;
      od.reserve(1);
      od.push(float(qo.x()), float(qo.y()), float(qo.z()), 3.0f, label, 0.5f, 0, 0, 1, 1);
      od.finish();
      EnergyInputs oi;
      oi.hand_model = &model;
      oi.object_model = &*object;
      oi.object_data = &od;
      oi.previous = oi.before_previous = pose;
      double expected = 0;
      if (label == std::uint8_t(PartLabel::kObject)) {
        for (const IsotropicGaussian& o : placed) {
          const Eigen::Vector3d m(float(o.mean.x()), float(o.mean.y()), float(o.mean.z()));
          const Eigen::Vector3d qf(float(qo.x()), float(qo.y()), float(qo.z()));
          const double d = (m - qf).norm();
          expected += (1 - d / 300.0) * 0.5 * d * d;
        }
      }
      EXPECT_NEAR(value(term, oi, pose), expected, 1e-5 * expected + 1e-9) << int(label);
    }
  }
}

// ---- TouchSet (private, energy/touch_set.h) ----

using internal::TouchSet;

struct TouchFixture {
  HandModel model;
  HandKinematics kin;
  int k = 0;            // the index fingertip Gaussian
  Eigen::Vector3d out;  // along the index finger, beyond its tip
  double sigma_l = 4.0;
  double t_d = 0;
  std::vector<IsotropicGaussian> object;

  TouchFixture() {
    EXPECT_TRUE(model.evaluate(restPose().hand, &kin, false).ok());
    k = model.fingertipGaussian(HandFinger::kIndex);
    out = (kin.fingertip(HandFinger::kIndex) - kin.keypoints[std::size_t(HandKeypoint::kIndexDip)])
              .normalized();
    t_d = kin.gaussians[std::size_t(k)].sigma + sigma_l;
    object.resize(3);
    for (std::size_t i = 0; i < object.size(); ++i) {
      object[i].mean = Eigen::Vector3d(1000.0 + 100.0 * double(i), 0, 0);  // far from the hand
      object[i].sigma = 10;
    }
    object[1].sigma = sigma_l;
  }
  // Object Gaussian 1 at `factor` · t_d from the fingertip Gaussian, beyond the tip.
  void place(double factor) {
    object[1].mean = kin.gaussians[std::size_t(k)].mean + factor * t_d * out;
  }
  Status update(TouchSet* set, const TouchOptions& options = {}) {
    return set->update(model, kin, object.data(), int(object.size()), options);
  }
};

TEST(TouchSet, AddsKeepsAndReleasesWithHysteresis) {
  TouchFixture fx;
  TouchSet set;
  fx.place(0.9);  // closer than σ_k + σ_l: added
  ASSERT_TRUE(fx.update(&set).ok());
  ASSERT_EQ(set.constraints().size(), 1u);
  EXPECT_EQ(set.constraints()[0].hand_gaussian, fx.k);
  EXPECT_EQ(set.constraints()[0].object_gaussian, 1);
  EXPECT_DOUBLE_EQ(set.constraints()[0].target_mm, fx.t_d);
  ASSERT_TRUE(fx.update(&set).ok());  // no duplicate
  EXPECT_EQ(set.constraints().size(), 1u);

  fx.place(1.2);  // between t_d and 1.25 t_d: kept, target unchanged
  ASSERT_TRUE(fx.update(&set).ok());
  ASSERT_EQ(set.constraints().size(), 1u);
  EXPECT_DOUBLE_EQ(set.constraints()[0].target_mm, fx.t_d);
  TouchSet fresh;  // … but a new contact is not made there
  ASSERT_TRUE(fx.update(&fresh).ok());
  EXPECT_TRUE(fresh.constraints().empty());

  fx.place(1.3);  // past release_factor · t_d: released
  ASSERT_TRUE(fx.update(&set).ok());
  EXPECT_TRUE(set.constraints().empty());

  // A wider release factor keeps it longer.
  TouchOptions wide;
  wide.release_factor = 2.0;
  fx.place(0.5);
  ASSERT_TRUE(fx.update(&set, wide).ok());
  fx.place(1.9);
  ASSERT_TRUE(fx.update(&set, wide).ok());
  EXPECT_EQ(set.constraints().size(), 1u);
  fx.place(2.1);
  ASSERT_TRUE(fx.update(&set, wide).ok());
  EXPECT_TRUE(set.constraints().empty());

  // No object: cleared.
  fx.place(0.5);
  ASSERT_TRUE(fx.update(&set).ok());
  ASSERT_EQ(set.constraints().size(), 1u);
  ASSERT_TRUE(set.update(fx.model, fx.kin, nullptr, 0).ok());
  EXPECT_TRUE(set.constraints().empty());
  // A smaller object drops the contacts whose Gaussian it no longer has.
  ASSERT_TRUE(fx.update(&set).ok());
  ASSERT_TRUE(set.update(fx.model, fx.kin, fx.object.data(), 1).ok());
  EXPECT_TRUE(set.constraints().empty());
}

TEST(TouchSet, RejectsBadOptionsAndNullList) {
  // The options are checked once, by TouchOptions::validate (Tracker::create); update() takes
  // them as valid.
  TouchOptions bad;
  bad.release_factor = 1.0;
  Status s = bad.validate();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "touch.release_factor = 1")) << s.message();
  bad.release_factor = std::nan("");
  EXPECT_TRUE(contains(bad.validate().message(), "touch.release_factor")) << s.message();
  bad.release_factor = 11;
  EXPECT_FALSE(bad.validate().ok());
  EXPECT_TRUE(TouchOptions{}.validate().ok());
  TouchFixture fx;
  TouchSet set;
  fx.place(0.5);
  ASSERT_TRUE(fx.update(&set).ok());
  s = set.update(fx.model, fx.kin, nullptr, 3);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.message(), "object_count = 3")) << s.message();
  s = set.update(fx.model, fx.kin, fx.object.data(), -1);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  // Errors leave the set as it was.
  EXPECT_EQ(set.constraints().size(), 1u);
}

TEST(TouchSet, FindsContactsOfARenderedGrasp) {
  // The Rigid script holds its box with four fingertips.
  auto scene = renderedScene(BenchmarkSequence::kRigid, 2.0, false, 32);
  ASSERT_TRUE(scene.ok()) << scene.status().toString();
  HandKinematics kin;
  ASSERT_TRUE((*scene)->hand_model.evaluate((*scene)->truth.hand, &kin, false).ok());
  const std::vector<IsotropicGaussian> placed =
      (*scene)->object_model.gaussiansInCamera((*scene)->truth.object);
  TouchSet set;
  ASSERT_TRUE(set.update((*scene)->hand_model, kin, placed.data(), int(placed.size())).ok());
  std::printf("[touch] Rigid@2s: %zu touch constraints at the true pose\n",
              set.constraints().size());
  EXPECT_GE(set.constraints().size(), 1u);
  for (const TouchConstraint& c : set.constraints()) {
    EXPECT_TRUE((*scene)->hand_model.gaussian(c.hand_gaussian).fingertip);
    EXPECT_LT((kin.gaussians[std::size_t(c.hand_gaussian)].mean -
               placed[std::size_t(c.object_gaussian)].mean)
                  .norm(),
              c.target_mm);
  }
}

// ---- No allocation per evaluation ----
//
// An evaluation validates its inputs and poses the scene; neither may allocate (both once
// built error strings eagerly: these tests found it).

struct SteadyStateScene {
  std::unique_ptr<EnergyScene> scene;
  std::vector<EnergyState> states;
  std::vector<EnergyInputs> inputs;
};

SteadyStateScene steadyStateScene() {
  SteadyStateScene s;
  auto scene = randomScene(31);
  EXPECT_TRUE(scene.ok()) << scene.status().toString();
  if (!scene.ok()) return s;
  s.scene = std::move(*scene);
  for (int k = 0; k < 5; ++k) s.states.push_back(randomState(*s.scene, 700 + std::uint64_t(k)));
  for (const EnergyState& st : s.states) s.inputs.push_back(stateInputs(*s.scene, st));
  return s;
}

// Allocations of CombinedEnergy evaluations (with and without gradient) after a first call.
void expectCombinedEvaluationsDoNotAllocate(const SteadyStateScene& s) {
  for (EnergyPrecision p : {EnergyPrecision::kFast, EnergyPrecision::kReference}) {
    for (EnergyKind kind : {EnergyKind::kAlign, EnergyKind::kLabel, EnergyKind::kVal}) {
      auto energy = CombinedEnergy::create(kind, EnergyWeights{}, withPrecision(p));
      ASSERT_TRUE(energy.ok());
      std::array<double, kSceneNumParams> g{};
      double v = 0;
      ASSERT_TRUE((*energy)->evaluate(s.inputs[0], s.states[0].pose, &v, g.data()).ok());
      bool all_ok = true;
      const long n = allocationsDuring([&] {
        for (int round = 0; round < 3; ++round) {
          all_ok &= (*energy)->evaluate(s.inputs[0], s.states[0].pose, &v, g.data()).ok();
          for (std::size_t k = 0; k < s.states.size(); ++k) {
            all_ok &= (*energy)->evaluate(s.inputs[k], s.states[k].pose, &v, g.data()).ok();
            all_ok &= (*energy)->evaluate(s.inputs[k], s.states[k].pose, &v, nullptr).ok();
          }
        }
      });
      EXPECT_TRUE(all_ok);
      EXPECT_EQ(n, 0) << (*energy)->name() << " " << precisionName(p) << ": " << n
                      << " allocations in 33 evaluations";
    }
  }
}

TEST(SteadyState, EvaluationsDoNotAllocate) {
  const SteadyStateScene s = steadyStateScene();
  ASSERT_NE(s.scene, nullptr);
  ASSERT_GE(s.inputs[0].touch_count, 1);
  expectCombinedEvaluationsDoNotAllocate(s);
}

// The first bug alone: validate with touch constraints.
TEST(SteadyState, ValidateWithTouchesDoesNotAllocate) {
  const SteadyStateScene s = steadyStateScene();
  ASSERT_NE(s.scene, nullptr);
  ASSERT_GE(s.inputs[0].touch_count, 1);
  bool ok = true;
  EXPECT_EQ(allocationsDuring([&] { ok &= s.inputs[0].validate().ok(); }), 0);
  EXPECT_TRUE(ok);
}

// The second bug alone: no touches, so validate does not allocate (checked), yet evaluate does.
TEST(SteadyState, EvaluationsWithoutTouchesDoNotAllocate) {
  SteadyStateScene s = steadyStateScene();
  ASSERT_NE(s.scene, nullptr);
  for (EnergyInputs& in : s.inputs) {
    in.touches = nullptr;
    in.touch_count = 0;
  }
  expectCombinedEvaluationsDoNotAllocate(s);
}

TEST(SteadyState, ValidateWithoutTouchesDataSelfOverlapAndTouchSetDoNotAllocate) {
  SteadyStateScene s = steadyStateScene();
  ASSERT_NE(s.scene, nullptr);
  s.inputs[0].touches = nullptr;
  s.inputs[0].touch_count = 0;
  bool ok = true;
  EXPECT_EQ(allocationsDuring([&] { ok &= s.inputs[0].validate().ok(); }), 0);
  EXPECT_TRUE(ok);
  (void)dataSelfOverlap(&s.scene->hand_data, &s.scene->object_data);
  EXPECT_EQ(
      allocationsDuring([&] { (void)dataSelfOverlap(&s.scene->hand_data, &s.scene->object_data); }),
      0);
  TouchFixture fx;
  TouchSet set;
  fx.place(0.5);
  ASSERT_TRUE(fx.update(&set).ok());
  EXPECT_EQ(allocationsDuring([&] {
              for (double f : {2.0, 0.5, 1.1, 0.5}) {
                fx.place(f);
                (void)fx.update(&set);
              }
            }),
            0);
}

}  // namespace
}  // namespace hotrack::energy_test

// PoseTerm, the public extension point for a term of one's own (energy.h "Terms of your own"):
// a sample user term that reads every kind of quantity the view offers and writes every kind of
// derivative the gradient sink takes, checked through the bridge against central differences
// (checkGradient) at many random states; the value-only path against the gradient path; the
// term inside a CombinedEnergy (add); and the errors: bad adds, a non-finite value, bad
// CombinedEnergy::add arguments, each named and leaving the term usable. Public API only.
#include <gtest/gtest.h>
#include <hotrack/energy.h>
#include <hotrack/gradient_check.h>
#include <hotrack/hand_model.h>
#include <hotrack/object_model.h>
#include <hotrack/optimizer.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>

using namespace hotrack;

namespace {

// The sample term: a sum of pieces, one per kind of derivative, all smooth (C¹ at least):
//   keypoints    |p_indexTip − a|² + (max(0, h − (n·p_wrist − d)))²   (a hinge: above a plane)
//   Gaussians    |μ_7 − b|² (hand) + Σ_l (n·μ_l − d)² / 100 (object)
//   object point |T_o c − c*|² for a point c fixed in the object's frame
//   parameters   (θ_3 − 0.2)² + |t_o − t*|² / 10
class SampleTerm final : public PoseTerm {
 public:
  const char* name() const override { return "sample"; }
  double energy(const PoseTermView& scene, PoseTermGradient* gradient) override {
    ++calls;
    double e = 0;
    // Keypoints.
    const Eigen::Vector3d tip = scene.keypoint(HandKeypoint::kIndexTip);
    e += (tip - a).squaredNorm();
    if (gradient) {
      EXPECT_TRUE(gradient->addKeypoint(HandKeypoint::kIndexTip, 2.0 * (tip - a)).ok());
    }
    const Eigen::Vector3d& wrist = scene.keypoint(HandKeypoint::kWrist);
    const double below = std::max(0.0, h - (n.dot(wrist) - d));
    e += below * below;
    if (gradient) {
      EXPECT_TRUE(gradient->addKeypoint(HandKeypoint::kWrist, -2.0 * below * n).ok());
    }
    // Hand and object Gaussians.
    const Eigen::Vector3d& mu = scene.hand().gaussians[7].mean;
    e += (mu - b).squaredNorm();
    if (gradient) {
      EXPECT_TRUE(gradient->addHandGaussian(7, 2.0 * (mu - b)).ok());
    }
    for (std::size_t l = 0; l < scene.objectMeans().size(); ++l) {
      const double r = n.dot(scene.objectMeans()[l]) - d;
      e += r * r / 100.0;
      if (gradient) {
        EXPECT_TRUE(gradient->addObjectGaussian(int(l), 2.0 * r / 100.0 * n).ok());
      }
    }
    // A point on the object.
    const Eigen::Vector3d c = scene.pose().object * c_local;
    e += (c - c_target).squaredNorm();
    if (gradient) {
      EXPECT_TRUE(gradient->addObjectPoint(c, 2.0 * (c - c_target)).ok());
    }
    // Parameters directly.
    const double theta = scene.pose().hand.angles[3];
    e += (theta - 0.2) * (theta - 0.2);
    if (gradient) {
      EXPECT_TRUE(gradient->addParam(kHandNumGlobalDofs + 3, 2.0 * (theta - 0.2)).ok());
    }
    const Eigen::Vector3d dt = scene.pose().object.translation - t_target;
    e += dt.squaredNorm() / 10.0;
    for (int k = 0; k < 3 && gradient; ++k)
      EXPECT_TRUE(gradient->addParam(kSceneObjectOffset + k, 2.0 * dt[k] / 10.0).ok());
    return e;
  }

  Eigen::Vector3d a{20, -30, 480};
  Eigen::Vector3d b{-10, 10, 520};
  Eigen::Vector3d n = Eigen::Vector3d(0.2, -1, 0.1).normalized();  // "up" in camera y-down
  double d = 0;
  double h = 40;
  Eigen::Vector3d c_local{20, 30, 45};
  Eigen::Vector3d c_target{60, 0, 540};
  Eigen::Vector3d t_target{40, 10, 560};
  int calls = 0;
};

// A term that makes one kind of mistake.
class BadTerm final : public PoseTerm {
 public:
  explicit BadTerm(std::function<double(const PoseTermView&, PoseTermGradient*)> body)
      : body_(std::move(body)) {}
  const char* name() const override { return "bad"; }
  double energy(const PoseTermView& scene, PoseTermGradient* gradient) override {
    return body_(scene, gradient);
  }
  std::function<double(const PoseTermView&, PoseTermGradient*)> body_;
};

struct Scene {
  HandModel hand_model;
  ObjectModel object_model;
  ScenePose base;
  Scene() {
    ObjectShapeSpec box;
    box.shape = ObjectShape::kBox;
    box.size_mm = Eigen::Vector3d(40, 60, 90);
    auto object = ObjectModel::fromShape(box);
    EXPECT_TRUE(object.ok()) << object.status().toString();
    if (object.ok()) object_model = *object;
    base.hand.translation = Eigen::Vector3d(0, 0, 500);
    base.hand.rotation =
        Eigen::AngleAxisd(2.5, Eigen::Vector3d(0.3, 0.2, 1).normalized()).toRotationMatrix();
    base.object =
        RigidPose::fromAxisAngle(Eigen::Vector3d(0.3, -0.5, 0.2), Eigen::Vector3d(30, 20, 540));
  }
  EnergyInputs inputs(bool with_object = true) const {
    EnergyInputs in;
    in.hand_model = &hand_model;
    in.object_model = with_object ? &object_model : nullptr;
    in.previous = in.before_previous = base;
    return in;
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

// base moved at random: translations ± 40 mm, rotations ± 0.5 rad, joint angles ± 0.5 rad.
ScenePose randomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::array<double, kSceneNumParams> delta{};
  for (int k = 0; k < kSceneNumParams; ++k) {
    const bool translation = k < 3 || (k >= kSceneObjectOffset && k < kSceneObjectOffset + 3);
    delta[std::size_t(k)] = u(rng) * (translation ? 40.0 : 0.5);
  }
  ScenePose p = scene().base;
  EXPECT_TRUE(p.applyIncrement(delta.data()).ok());
  return p;
}

// ---- The gradient through the bridge ----

TEST(PoseTerm, GradientMatchesCentralDifferencesAtRandomStates) {
  SampleTerm term;
  std::mt19937_64 rng(11);
  double worst = 0;
  int hinge_active = 0;
  for (int i = 0; i < 60; ++i) {
    const ScenePose pose = randomPose(rng);
    const EnergyInputs in = scene().inputs(/*with_object=*/i % 4 != 3);
    auto report = checkGradient(term, in, pose);
    ASSERT_TRUE(report.ok()) << report.status().toString();
    EXPECT_TRUE(report->passed) << "state " << i << "\n" << report->summary();
    worst = std::max(worst, report->max_relative_error);
    HandKinematics kin;
    ASSERT_TRUE(scene().hand_model.evaluate(pose.hand, &kin, false).ok());
    if (term.h - (term.n.dot(kin.keypoints[0]) - term.d) > 0) ++hinge_active;
  }
  EXPECT_GT(hinge_active, 0);  // the hinge piece was exercised, not only its zero side
  std::printf("[pose_term] worst relative error over 60 states %.2e (hinge active in %d)\n", worst,
              hinge_active);
}

TEST(PoseTerm, EveryParameterIsReachedAndTheValueOnlyPathAgrees) {
  SampleTerm term;
  std::mt19937_64 rng(5);
  const ScenePose pose = randomPose(rng);
  const EnergyInputs in = scene().inputs();
  double with_gradient = 0, value_only = 0;
  std::array<double, kSceneNumParams> g{};
  ASSERT_TRUE(term.evaluate(in, pose, &with_gradient, g.data()).ok());
  ASSERT_TRUE(term.evaluate(in, pose, &value_only, nullptr).ok());
  EXPECT_EQ(with_gradient, value_only);
  EXPECT_GT(value_only, 0);
  // The wrist, the index tip, Gaussian 7 and the object: every hand global DOF and every object
  // DOF has a non-zero derivative.
  for (int k = 0; k < kHandNumGlobalDofs; ++k) EXPECT_NE(g[std::size_t(k)], 0.0) << k;
  for (int k = kSceneObjectOffset; k < kSceneNumParams; ++k) EXPECT_NE(g[std::size_t(k)], 0.0) << k;
  EXPECT_TRUE(term.lastStatus().ok());
  EXPECT_EQ(term.calls, 2);
}

TEST(PoseTerm, ADescentStepLowersIt) {
  SampleTerm term;
  std::mt19937_64 rng(9);
  const ScenePose pose = randomPose(rng);
  const EnergyInputs in = scene().inputs();
  auto optimizer = Optimizer::create();
  ASSERT_TRUE(optimizer.ok());
  double before = 0, after = 0;
  ASSERT_TRUE(term.evaluate(in, pose, &before, nullptr).ok());
  ScenePose moved = pose;
  OptimizerReport report;
  ASSERT_TRUE((*optimizer)->minimize(term, in, &moved, &report).ok());
  ASSERT_TRUE(term.evaluate(in, moved, &after, nullptr).ok());
  EXPECT_LT(after, 0.5 * before) << before << " -> " << after;
}

// ---- Inside a CombinedEnergy ----

TEST(PoseTerm, AddedToACombinedEnergyItIsWeightedIn) {
  const double w = 2.5;
  // kReference: E_a in double precision, so the combined energy passes the default check.
  EnergyOptions options;
  options.precision = EnergyPrecision::kReference;
  auto plain = CombinedEnergy::create(EnergyKind::kVal, EnergyWeights(), options);
  auto with = CombinedEnergy::create(EnergyKind::kVal, EnergyWeights(), options);
  ASSERT_TRUE(plain.ok() && with.ok());
  const int before = (*with)->termCount();
  ASSERT_TRUE((*with)->add(std::make_unique<SampleTerm>(), w).ok());
  ASSERT_EQ((*with)->termCount(), before + 1);
  EXPECT_STREQ((*with)->term(before).name(), "sample");
  EXPECT_EQ((*with)->termWeight(before), w);
  SampleTerm alone;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 10; ++i) {
    const ScenePose pose = randomPose(rng);
    const EnergyInputs in = scene().inputs();
    double e0 = 0, e1 = 0, es = 0;
    std::array<double, kSceneNumParams> g0{}, g1{}, gs{};
    ASSERT_TRUE((*plain)->evaluate(in, pose, &e0, g0.data()).ok());
    ASSERT_TRUE((*with)->evaluate(in, pose, &e1, g1.data()).ok());
    ASSERT_TRUE(alone.evaluate(in, pose, &es, gs.data()).ok());
    EXPECT_NEAR(e1, e0 + w * es, 1e-9 * std::abs(e1));
    EXPECT_EQ((*with)->lastTermValues()[std::size_t(before)], es);
    for (int k = 0; k < kSceneNumParams; ++k) {
      const std::size_t j = std::size_t(k);
      EXPECT_NEAR(g1[j], g0[j] + w * gs[j], 1e-9 * (std::abs(g1[j]) + 1)) << sceneParamName(k);
    }
    auto report = checkGradient(**with, in, pose);
    ASSERT_TRUE(report.ok());
    EXPECT_TRUE(report->passed) << report->summary();
  }
}

TEST(PoseTerm, CombinedEnergyAddRejectsBadArguments) {
  auto e = CombinedEnergy::create(EnergyKind::kAlign);
  ASSERT_TRUE(e.ok());
  const int count = (*e)->termCount();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Status s = (*e)->add(nullptr, 1.0);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("null"), std::string::npos) << s.message();
  for (double w : {-1.0, nan, std::numeric_limits<double>::infinity(), 1e300}) {
    s = (*e)->add(std::make_unique<SampleTerm>(), w);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << w;
    EXPECT_NE(s.message().find("weight of 'sample'"), std::string::npos) << s.message();
  }
  EXPECT_TRUE((*e)->add(std::make_unique<SampleTerm>(), 0.0).ok());  // left out, as in create
  EXPECT_EQ((*e)->termCount(), count);
  EXPECT_EQ(int((*e)->lastTermValues().size()), count);
  // Still usable.
  double v = 0;
  EXPECT_TRUE((*e)->evaluate(scene().inputs(), scene().base, &v, nullptr).ok());
}

// ---- A term's own mistakes ----
//
// The terms below drop the Status of their bad add calls on purpose ((void)): a failed add is
// recorded, and what is tested is that the evaluation then fails by itself, naming it.

struct Mistake {
  const char* name;
  std::function<double(const PoseTermView&, PoseTermGradient*)> body;
  const char* message;  // a piece of the error
  bool needs_gradient;  // the mistake is in an add, so only shows with a gradient
};

TEST(PoseTerm, ATermsMistakesAreErrorsNamingThem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d one(1, 1, 1);
  const std::vector<Mistake> mistakes = {
      {"nan value", [&](const PoseTermView&, PoseTermGradient*) { return nan; },
       "the value is not finite", false},
      {"infinite value",
       [](const PoseTermView&, PoseTermGradient*) {
         return std::numeric_limits<double>::infinity();
       },
       "the value is not finite", false},
      {"keypoint 21",
       [&](const PoseTermView&, PoseTermGradient* g) {
         if (g) (void)g->addKeypoint(static_cast<HandKeypoint>(21), one);
         return 1.0;
       },
       "addKeypoint(21): index out of range [0, 21)", true},
      {"hand gaussian 30",
       [&](const PoseTermView&, PoseTermGradient* g) {
         if (g) (void)g->addHandGaussian(30, one);
         return 1.0;
       },
       "addHandGaussian(30): index out of range [0, 30)", true},
      {"object gaussian -1",
       [&](const PoseTermView&, PoseTermGradient* g) {
         if (g) (void)g->addObjectGaussian(-1, one);
         return 1.0;
       },
       "addObjectGaussian(-1): index out of range", true},
      {"param 32",
       [&](const PoseTermView&, PoseTermGradient* g) {
         if (g) (void)g->addParam(32, 1.0);
         return 1.0;
       },
       "addParam(32): index out of range [0, 32)", true},
      {"nan derivative",
       [&](const PoseTermView&, PoseTermGradient* g) {
         if (g) (void)g->addParam(3, nan);
         return 1.0;
       },
       "addParam(3): the derivative is not finite", true},
      {"nan keypoint derivative",
       [&](const PoseTermView&, PoseTermGradient* g) {
         if (g) (void)g->addKeypoint(HandKeypoint::kWrist, Eigen::Vector3d(0, nan, 0));
         return 1.0;
       },
       "addKeypoint(0): the derivative is not finite", true},
      {"nan object point",
       [&](const PoseTermView&, PoseTermGradient* g) {
         if (g) (void)g->addObjectPoint(Eigen::Vector3d(nan, 0, 0), one);
         return 1.0;
       },
       "addObjectPoint: the point is not finite", true},
  };
  const EnergyInputs in = scene().inputs();
  for (const Mistake& m : mistakes) {
    BadTerm term(m.body);
    double value = -7;
    std::array<double, kSceneNumParams> g;
    g.fill(-7);
    const Status s = term.evaluate(in, scene().base, &value, g.data());
    ASSERT_FALSE(s.ok()) << m.name;
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << m.name;
    EXPECT_NE(s.message().find("pose term 'bad'"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(m.message), std::string::npos) << m.name << ": " << s.message();
    EXPECT_EQ(s.message(), term.lastStatus().message());
    EXPECT_EQ(value, -7) << m.name << ": nothing written on an error";
    for (double x : g) EXPECT_EQ(x, -7) << m.name;
    // Through the base interface (the optimiser, checkGradient): the same error, since
    // evaluate is EnergyTerm's own and reads lastStatus(); nothing written.
    EnergyTerm& base = term;
    double via_base = -7;
    std::array<double, kSceneNumParams> gb;
    gb.fill(-7);
    const Status sb = base.evaluate(in, scene().base, &via_base, gb.data());
    ASSERT_FALSE(sb.ok()) << m.name;
    EXPECT_EQ(sb.message(), s.message()) << m.name;
    EXPECT_EQ(via_base, -7) << m.name;
    EXPECT_EQ(gb[0], -7) << m.name;
    auto report = checkGradient(term, in, scene().base);
    EXPECT_TRUE(!report.ok() || !report->passed) << m.name;
    auto optimizer = Optimizer::create();
    ASSERT_TRUE(optimizer.ok());
    ScenePose pose = scene().base;
    const Status opt = (*optimizer)->minimize(term, in, &pose, nullptr);
    EXPECT_FALSE(opt.ok()) << m.name;
    EXPECT_TRUE(pose.finite()) << m.name;
    // The value-only path sees the value mistakes, not the add mistakes (no adds happen).
    const Status value_only = term.evaluate(in, scene().base, &value, nullptr);
    EXPECT_EQ(value_only.ok(), m.needs_gradient) << m.name << ": " << value_only.toString();
  }
}

TEST(PoseTerm, AnObjectGaussianOfASceneWithoutObjectIsAnError) {
  BadTerm term([](const PoseTermView& scene, PoseTermGradient* g) {
    EXPECT_FALSE(scene.hasObject());
    EXPECT_TRUE(scene.objectMeans().empty());
    if (g) (void)g->addObjectGaussian(0, Eigen::Vector3d(1, 0, 0));
    return 0.0;
  });
  double v = 0;
  std::array<double, kSceneNumParams> g{};
  const Status s = term.evaluate(scene().inputs(/*with_object=*/false), scene().base, &v, g.data());
  EXPECT_NE(s.message().find("addObjectGaussian(0): index out of range [0, 0)"), std::string::npos)
      << s.toString();
}

TEST(PoseTerm, AfterAMistakeTheTermIsUsableAgain) {
  bool fail = true;
  BadTerm term([&](const PoseTermView& scene, PoseTermGradient* g) {
    const Eigen::Vector3d& p = scene.keypoint(HandKeypoint::kWrist);
    const HandKeypoint k = fail ? static_cast<HandKeypoint>(-1) : HandKeypoint::kWrist;
    if (g) (void)g->addKeypoint(k, 2.0 * p);
    return p.squaredNorm();
  });
  const EnergyInputs in = scene().inputs();
  double v = 0;
  std::array<double, kSceneNumParams> g{};
  EXPECT_FALSE(term.evaluate(in, scene().base, &v, g.data()).ok());
  fail = false;
  EXPECT_TRUE(term.evaluate(in, scene().base, &v, g.data()).ok());
  EXPECT_TRUE(term.lastStatus().ok());
  EXPECT_NEAR(v, scene().base.hand.translation.squaredNorm(), 1e-6);
  // The wrist is the hand's origin: ∂E/∂t_hand = 2 p.
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(g[std::size_t(k)], 2.0 * scene().base.hand.translation[k], 1e-9);
  // A null value is the base's error, unchanged.
  EXPECT_FALSE(term.evaluate(in, scene().base, nullptr, g.data()).ok());
  // Invalid inputs likewise (no hand model).
  EXPECT_FALSE(term.evaluate(EnergyInputs(), scene().base, &v, nullptr).ok());
}

}  // namespace

// Tests of the object model (§5 of Sridhar et al. 2016): the fitted one-sigma spheres cover the
// object's volume, the fit is deterministic under its seed, points-based models behave, and the
// 6-DOF increment matches its Jacobian.
//
// The interior points that judge a model are drawn here, by code independent of the library's
// samplers, with seeds that differ from the fit's.
#include "hotrack/object_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

using Eigen::Vector3d;
using hotrack::IsotropicGaussian;
using hotrack::ObjectFitOptions;
using hotrack::ObjectModel;
using hotrack::ObjectPointKind;
using hotrack::ObjectShape;
using hotrack::ObjectShapeSpec;
using hotrack::RigidPose;

// ---- independent helpers ----

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) / 9007199254740992.0);
}

ObjectShapeSpec box(double a, double b, double c) {
  ObjectShapeSpec s;
  s.shape = ObjectShape::kBox;
  s.size_mm = Vector3d(a, b, c);
  return s;
}
ObjectShapeSpec cylinder(double diameter, double height) {
  ObjectShapeSpec s;
  s.shape = ObjectShape::kCylinder;
  s.size_mm = Vector3d(diameter, height, 0);
  return s;
}
ObjectShapeSpec sphere(double diameter) {
  ObjectShapeSpec s;
  s.shape = ObjectShape::kSphere;
  s.size_mm = Vector3d(diameter, 0, 0);
  return s;
}

bool inside(const ObjectShapeSpec& s, const Vector3d& p) {
  switch (s.shape) {
    case ObjectShape::kBox: return (p.cwiseAbs() - s.size_mm / 2).maxCoeff() <= 0;
    case ObjectShape::kCylinder:
      return p.head<2>().norm() <= s.size_mm.x() / 2 && std::abs(p.z()) <= s.size_mm.y() / 2;
    case ObjectShape::kSphere: return p.norm() <= s.size_mm.x() / 2;
    case ObjectShape::kNone: return false;
  }
  return false;
}

// Half extents of the shape's bounding box.
Vector3d halfExtent(const ObjectShapeSpec& s) {
  switch (s.shape) {
    case ObjectShape::kBox: return s.size_mm / 2;
    case ObjectShape::kCylinder: return Vector3d(s.size_mm.x(), s.size_mm.x(), s.size_mm.y()) / 2;
    case ObjectShape::kSphere: return Vector3d::Constant(s.size_mm.x() / 2);
    case ObjectShape::kNone: return Vector3d::Zero();
  }
  return Vector3d::Zero();
}

template <typename Inside>
std::vector<Vector3d> interiorPoints(const Vector3d& half, Inside in, int count,
                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vector3d> out;
  while (static_cast<int>(out.size()) < count) {
    const Vector3d p(uniform(rng, -half.x(), half.x()), uniform(rng, -half.y(), half.y()),
                     uniform(rng, -half.z(), half.z()));
    if (in(p)) out.push_back(p);
  }
  return out;
}

std::vector<Vector3d> interiorPoints(const ObjectShapeSpec& s, int count, std::uint64_t seed) {
  return interiorPoints(
      halfExtent(s), [&s](const Vector3d& p) { return inside(s, p); }, count, seed);
}

// Fraction of `points` within one sigma (scaled by `scale`) of some Gaussian.
double coverage(const std::vector<IsotropicGaussian>& gaussians,
                const std::vector<Vector3d>& points, double scale = 1.0) {
  int covered = 0;
  for (const Vector3d& p : points) {
    for (const IsotropicGaussian& g : gaussians) {
      if ((p - g.mean).norm() <= scale * g.sigma) {
        ++covered;
        break;
      }
    }
  }
  return static_cast<double>(covered) / static_cast<double>(points.size());
}

// Volume of the union of the one-sigma spheres outside the shape, relative to the shape's
// volume (Monte Carlo over the shape's box grown by the largest sigma).
template <typename Inside>
double overshoot(const std::vector<IsotropicGaussian>& gaussians, const Vector3d& half, Inside in,
                 double volume) {
  double largest = 0;
  for (const IsotropicGaussian& g : gaussians) largest = std::max(largest, g.sigma);
  const Vector3d grown = half + Vector3d::Constant(largest);
  std::mt19937_64 rng(77);
  const int n = 40000;
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const Vector3d p(uniform(rng, -grown.x(), grown.x()), uniform(rng, -grown.y(), grown.y()),
                     uniform(rng, -grown.z(), grown.z()));
    if (in(p)) continue;
    for (const IsotropicGaussian& g : gaussians) {
      if ((p - g.mean).squaredNorm() <= g.sigma * g.sigma) {
        ++hits;
        break;
      }
    }
  }
  return hits / static_cast<double>(n) * 8 * grown.prod() / volume;
}

double volume(const ObjectShapeSpec& s) {
  const double pi = 3.14159265358979323846;
  switch (s.shape) {
    case ObjectShape::kBox: return s.size_mm.prod();
    case ObjectShape::kCylinder: return pi * s.size_mm.x() * s.size_mm.x() / 4 * s.size_mm.y();
    case ObjectShape::kSphere: return pi / 6 * std::pow(s.size_mm.x(), 3);
    case ObjectShape::kNone: return 0;
  }
  return 0;
}

ObjectFitOptions withGaussians(int n, int seed = 7) {
  ObjectFitOptions o;
  o.n_gaussians = n;
  o.seed = seed;
  return o;
}

// ---- coverage of the primitives ----

class ObjectCoverageTest : public testing::TestWithParam<std::tuple<int, int>> {
 protected:
  static ObjectShapeSpec shapeOf(int index) {
    switch (index) {
      case 0: return box(60, 40, 100);
      case 1: return cylinder(70, 120);
      default: return sphere(80);
    }
  }
};

TEST_P(ObjectCoverageTest, OneSigmaSpheresCoverTheVolumeAndCentresAreInside) {
  const ObjectShapeSpec spec = shapeOf(std::get<0>(GetParam()));
  const int n = std::get<1>(GetParam());
  const auto t0 = std::chrono::steady_clock::now();
  const hotrack::Expected<ObjectModel> model = ObjectModel::fromShape(spec, withGaussians(n));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(model.ok()) << model.status().toString();
  RecordProperty("fit_ms", std::to_string(ms));
  ASSERT_EQ(model->gaussianCount(), n);
  ASSERT_EQ(model->labels().size(), std::size_t(n));
  for (hotrack::PartLabel l : model->labels()) EXPECT_EQ(l, hotrack::PartLabel::kObject);
  for (const IsotropicGaussian& g : model->localGaussians()) {
    EXPECT_TRUE(inside(spec, g.mean)) << "centre " << g.mean.transpose() << " outside the "
                                      << hotrack::objectShapeName(spec.shape);
    EXPECT_TRUE(std::isfinite(g.sigma) && g.sigma > 0);
    EXPECT_EQ(g.weight, 1.0);
  }
  // Judged on 20000 interior points from another generator and seed. With the default options
  // 30 fit seeds of each case all cover 0.965–0.987; the standard error of this estimate is
  // about 0.0012.
  const std::vector<Vector3d> test_points = interiorPoints(spec, 20000, 2024);
  const double covered = coverage(model->localGaussians(), test_points);
  EXPECT_GE(covered, 0.95) << hotrack::objectShapeName(spec.shape) << " N_o = " << n;
  // The spheres model the volume, not much more: the union's volume outside the shape stays a
  // fraction of the shape's (measured 0.19–0.49; fewer Gaussians, larger spheres, more).
  const double limit = n <= 12 ? 0.8 : n <= 32 ? 0.5 : 0.4;
  const double outside = overshoot(
      model->localGaussians(), halfExtent(spec),
      [&spec](const Vector3d& p) { return inside(spec, p); }, volume(spec));
  EXPECT_LE(outside, limit) << hotrack::objectShapeName(spec.shape) << " N_o = " << n;
  // The corners are the scene's (docs/sequence-format.md).
  EXPECT_EQ(model->localCorners(), hotrack::objectCornersLocal(spec));
}

std::string shapeCaseName(const testing::TestParamInfo<std::tuple<int, int>>& info) {
  static const char* const kNames[] = {"box", "cylinder", "sphere"};
  return std::string(kNames[std::get<0>(info.param)]) + "_" +
         std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(ObjectShapes, ObjectCoverageTest,
                         testing::Combine(testing::Values(0, 1, 2), testing::Values(12, 32, 64)),
                         shapeCaseName);

TEST(ObjectModelTest, CoverageCheckCanFail) {
  // The measure above is not lenient: spheres shrunk to 80 % of the fitted sigma cover far
  // less than 95 % (about 75 %), and so would a fit whose sigmas were too small.
  const ObjectShapeSpec spec = box(60, 40, 100);
  const hotrack::Expected<ObjectModel> model = ObjectModel::fromShape(spec, withGaussians(32));
  ASSERT_TRUE(model.ok());
  const std::vector<Vector3d> test_points = interiorPoints(spec, 20000, 2024);
  EXPECT_LT(coverage(model->localGaussians(), test_points, 0.8), 0.9);
  // And the lower quantile option does make the spheres smaller.
  ObjectFitOptions tight = withGaussians(32);
  tight.coverage_quantile = 0.6;
  const hotrack::Expected<ObjectModel> small = ObjectModel::fromShape(spec, tight);
  ASSERT_TRUE(small.ok());
  EXPECT_LT(coverage(small->localGaussians(), test_points), 0.95);
}

TEST(ObjectModelTest, OneAndTheMaximumNumberOfGaussiansWork) {
  for (int n : {1, hotrack::kMaxObjectGaussians}) {
    const hotrack::Expected<ObjectModel> model =
        ObjectModel::fromShape(cylinder(70, 120), withGaussians(n));
    ASSERT_TRUE(model.ok()) << model.status().toString();
    EXPECT_EQ(model->gaussianCount(), n);
    EXPECT_GE(coverage(model->localGaussians(), interiorPoints(cylinder(70, 120), 5000, 3)), 0.95);
  }
}

// ---- determinism ----

TEST(ObjectModelTest, SameSeedGivesTheSameModelAndAnotherSeedAnother) {
  for (const ObjectShapeSpec& spec : {box(60, 40, 100), cylinder(70, 120), sphere(80)}) {
    const auto a = ObjectModel::fromShape(spec, withGaussians(24, 11));
    const auto b = ObjectModel::fromShape(spec, withGaussians(24, 11));
    const auto c = ObjectModel::fromShape(spec, withGaussians(24, 12));
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    EXPECT_TRUE(*a == *b);
    for (int i = 0; i < 24; ++i) {
      EXPECT_EQ(a->localGaussians()[std::size_t(i)].mean, b->localGaussians()[std::size_t(i)].mean);
      EXPECT_EQ(a->localGaussians()[std::size_t(i)].sigma,
                b->localGaussians()[std::size_t(i)].sigma);
    }
    EXPECT_TRUE(*a != *c);
    int moved = 0;
    for (int i = 0; i < 24; ++i)
      if ((a->localGaussians()[std::size_t(i)].mean - c->localGaussians()[std::size_t(i)].mean)
              .norm() > 1e-6)
        ++moved;
    EXPECT_GT(moved, 12) << "another seed should give another arrangement";
  }
}

TEST(ObjectModelTest, TheEngineIsTheStandardOne) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64. The fit's numbers
  // are built from this raw output only, so a seed means the same on every platform.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
}

// Box 60 × 40 × 100, N_o = 12, seed 1, other options default.
constexpr double kGoldenSumSigma = 262.34476777120375;
constexpr double kGoldenFirstSigma = 24.01976553304463;
constexpr double kGoldenFirstMean[3] = {-14.688302599804045, 1.7803422475623429,
                                        39.454512796486746};

TEST(ObjectModelTest, AFixedSeedGivesAFixedModel) {
  // Pins the fit's output so that any change of its numbers (algorithm, or an
  // implementation-defined step creeping in) is noticed. Tolerance far below any real change.
  const auto model = ObjectModel::fromShape(box(60, 40, 100), withGaussians(12, 1));
  ASSERT_TRUE(model.ok());
  double sum_sigma = 0;
  Vector3d sum_mean = Vector3d::Zero();
  for (const IsotropicGaussian& g : model->localGaussians()) {
    sum_sigma += g.sigma;
    sum_mean += g.mean;
  }
  const hotrack::IsotropicGaussian& first = model->localGaussians().front();
  // Values printed by this test on x86-64 / libstdc++; see the message when it fails.
  std::ostringstream m;
  m.precision(17);
  m << "sum_sigma " << sum_sigma << " sum_mean " << sum_mean.transpose() << " first "
    << first.mean.transpose() << " " << first.sigma;
  EXPECT_NEAR(sum_sigma, kGoldenSumSigma, 1e-9) << m.str();
  EXPECT_NEAR(first.sigma, kGoldenFirstSigma, 1e-9) << m.str();
  EXPECT_NEAR(first.mean.x(), kGoldenFirstMean[0], 1e-9) << m.str();
  EXPECT_NEAR(first.mean.y(), kGoldenFirstMean[1], 1e-9) << m.str();
  EXPECT_NEAR(first.mean.z(), kGoldenFirstMean[2], 1e-9) << m.str();
}

// ---- options ----

TEST(ObjectModelTest, OutOfRangeOptionsAreRejectedNamingTheField) {
  struct Case {
    ObjectFitOptions options;
    const char* field;
  };
  std::vector<Case> cases;
  for (int n : {0, -3, hotrack::kMaxObjectGaussians + 1, 100000}) {
    Case c{ObjectFitOptions(), "n_gaussians"};
    c.options.n_gaussians = n;
    cases.push_back(c);
  }
  {
    Case c{ObjectFitOptions(), "seed"};
    c.options.seed = -1;
    cases.push_back(c);
  }
  for (int s : {0, 15, 4097}) {
    Case c{ObjectFitOptions(), "samples_per_gaussian"};
    c.options.samples_per_gaussian = s;
    cases.push_back(c);
  }
  for (double q : {0.4, 1.01, std::nan("")}) {
    Case c{ObjectFitOptions(), "coverage_quantile"};
    c.options.coverage_quantile = q;
    cases.push_back(c);
  }
  for (double v : {-1.0, 0.001, 2e4, std::nan("")}) {
    Case c{ObjectFitOptions(), "voxel_mm"};
    c.options.voxel_mm = v;
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    const hotrack::Status s = c.options.validate();
    EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s.message();
    const auto from_shape = ObjectModel::fromShape(box(60, 40, 100), c.options);
    EXPECT_FALSE(from_shape.ok());
    EXPECT_NE(from_shape.status().message().find(c.field), std::string::npos);
    const auto from_points = ObjectModel::fromPoints(interiorPoints(box(10, 10, 10), 100, 1),
                                                     ObjectPointKind::kInterior, c.options);
    EXPECT_FALSE(from_points.ok());
    EXPECT_NE(from_points.status().message().find(c.field), std::string::npos);
  }
  EXPECT_TRUE(ObjectFitOptions().validate().ok());
}

TEST(ObjectModelTest, BadShapesAreRejectedNamingTheSize) {
  EXPECT_FALSE(ObjectModel::fromShape(ObjectShapeSpec()).ok());  // shape none
  struct Case {
    ObjectShapeSpec spec;
    const char* field;
  };
  const Case cases[] = {
      {box(60, -40, 100), "size_mm[1]"},
      {box(0, 40, 100), "size_mm[0]"},
      {box(60, 40, std::nan("")), "size_mm[2]"},
      {cylinder(70, -1), "size_mm[1]"},
      {sphere(-5), "size_mm[0]"},
      {sphere(2e6), "size_mm[0]"},
      {box(60, 40, INFINITY), "size_mm[2]"},
  };
  for (const Case& c : cases) {
    const auto model = ObjectModel::fromShape(c.spec);
    ASSERT_FALSE(model.ok()) << c.field;
    EXPECT_EQ(model.status().code(), hotrack::StatusCode::kInvalidArgument);
    EXPECT_NE(model.status().message().find(c.field), std::string::npos)
        << model.status().message();
  }
  // Unused sizes do not matter and are kept at 0.
  ObjectShapeSpec s = sphere(80);
  s.size_mm.y() = -7;
  const auto model = ObjectModel::fromShape(s, withGaussians(4));
  ASSERT_TRUE(model.ok());
  EXPECT_EQ(model->shape().size_mm, Vector3d(80, 0, 0));
}

// ---- models from points ----

// Points on the surface of a box (faces chosen by area); open_bottom leaves out the −z face.
std::vector<Vector3d> boxSurface(const Vector3d& size, int count, bool open_bottom,
                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Vector3d h = size / 2;
  const double areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  std::vector<Vector3d> out;
  while (static_cast<int>(out.size()) < count) {
    const double u = uniform(rng, 0, 2 * (areas[0] + areas[1] + areas[2]));
    int face = 0;
    double acc = areas[0];
    while (face < 5 && u >= acc) acc += areas[++face / 2];
    const int axis = face / 2;
    const double sign = face % 2 ? 1.0 : -1.0;
    if (open_bottom && axis == 2 && sign < 0) continue;
    Vector3d p(uniform(rng, -h.x(), h.x()), uniform(rng, -h.y(), h.y()),
               uniform(rng, -h.z(), h.z()));
    p[axis] = sign * h[axis];
    out.push_back(p);
  }
  return out;
}

// The corners of a box of size `size` placed by `pose`.
std::vector<Vector3d> boxCorners(const Vector3d& size, const RigidPose& pose) {
  std::vector<Vector3d> out;
  for (int i = 0; i < 8; ++i)
    out.push_back(pose * Vector3d((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                  (i & 4 ? 0.5 : -0.5) * size.z()));
  return out;
}

double distanceToNearest(const Vector3d& p, const std::vector<Vector3d>& set) {
  double best = INFINITY;
  for (const Vector3d& q : set) best = std::min(best, (p - q).norm());
  return best;
}

TEST(ObjectModelTest, FromSurfacePointsOfABoxCoversTheBox) {
  const Vector3d size(60, 40, 100);
  const ObjectShapeSpec spec = box(size.x(), size.y(), size.z());
  const std::vector<Vector3d> surface = boxSurface(size, 6000, /*open_bottom=*/false, 5);
  for (int n : {12, 32}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto model =
        ObjectModel::fromPoints(surface, ObjectPointKind::kSurface, withGaussians(n));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(model.ok()) << model.status().toString();
    RecordProperty("fit_ms_" + std::to_string(n), std::to_string(ms));
    EXPECT_EQ(model->shape().shape, ObjectShape::kNone);
    ASSERT_EQ(model->gaussianCount(), n);
    for (const IsotropicGaussian& g : model->localGaussians())
      EXPECT_TRUE(inside(spec, g.mean)) << g.mean.transpose();
    const std::vector<Vector3d> test_points = interiorPoints(spec, 20000, 99);
    EXPECT_GE(coverage(model->localGaussians(), test_points), 0.95) << n;
    EXPECT_LE(overshoot(
                  model->localGaussians(), size / 2,
                  [&spec](const Vector3d& p) { return inside(spec, p); }, volume(spec)),
              n <= 12 ? 0.8 : 0.5);
    // Corners of the principal-axes box: x along the 100 mm edge, y along the 60 mm one.
    const auto& c = model->localCorners();
    ASSERT_TRUE(c[0] && c[1] && c[2]);
    const std::vector<Vector3d> truth = boxCorners(size, RigidPose());
    for (const auto& corner : c) EXPECT_LT(distanceToNearest(*corner, truth), 3.0);
    EXPECT_NEAR((*c[1] - *c[0]).norm(), 100, 2.0);
    EXPECT_NEAR((*c[2] - *c[0]).norm(), 60, 2.0);
  }
}

TEST(ObjectModelTest, FromAnOpenScanOfAPosedBoxCoversTheBoxInThePointsFrame) {
  // A scan without its bottom face (the box stood on a table), given in some other frame:
  // the model keeps that frame.
  const Vector3d size(60, 40, 100);
  const RigidPose pose = RigidPose::fromAxisAngle(Vector3d(0.3, -0.5, 0.9), Vector3d(5, -20, 40));
  std::vector<Vector3d> surface = boxSurface(size, 8000, /*open_bottom=*/true, 8);
  for (Vector3d& p : surface) p = pose * p;
  const auto model = ObjectModel::fromPoints(surface, ObjectPointKind::kSurface, withGaussians(32));
  ASSERT_TRUE(model.ok()) << model.status().toString();
  const ObjectShapeSpec spec = box(size.x(), size.y(), size.z());
  const RigidPose to_box = pose.inverse();
  for (const IsotropicGaussian& g : model->localGaussians())
    EXPECT_TRUE(inside(spec, to_box * g.mean)) << (to_box * g.mean).transpose();
  std::vector<Vector3d> test_points = interiorPoints(spec, 20000, 100);
  for (Vector3d& p : test_points) p = pose * p;
  EXPECT_GE(coverage(model->localGaussians(), test_points), 0.95);
  const std::vector<Vector3d> truth = boxCorners(size, pose);
  for (const auto& corner : model->localCorners()) {
    ASSERT_TRUE(corner);
    EXPECT_LT(distanceToNearest(*corner, truth), 4.0);
  }
}

TEST(ObjectModelTest, FromInteriorPointsOfACylinderCoversIt) {
  const ObjectShapeSpec spec = cylinder(70, 120);
  const std::vector<Vector3d> points = interiorPoints(spec, 5000, 4);
  for (int n : {12, 64}) {
    const auto model =
        ObjectModel::fromPoints(points, ObjectPointKind::kInterior, withGaussians(n));
    ASSERT_TRUE(model.ok()) << model.status().toString();
    for (const IsotropicGaussian& g : model->localGaussians())
      EXPECT_TRUE(inside(spec, g.mean)) << g.mean.transpose();
    EXPECT_GE(coverage(model->localGaussians(), interiorPoints(spec, 20000, 5)), 0.95);
  }
}

TEST(ObjectModelTest, FromTheSurfaceOfAnLShapeKeepsTheNotchEmpty) {
  // An L: the union of two boxes, [−40, 40] × [−10, 10] × [−40, −10] (foot) and
  // [−40, −10] × [−10, 10] × [−10, 40] (leg). Its closed surface encloses a non-convex volume;
  // no centre may sit in the notch (x > −10, z > −10), where a centroid of the whole would.
  auto in_foot = [](const Vector3d& p) {
    return std::abs(p.x()) <= 40 && std::abs(p.y()) <= 10 && p.z() >= -40 && p.z() <= -10;
  };
  auto in_leg = [](const Vector3d& p) {
    return p.x() >= -40 && p.x() <= -10 && std::abs(p.y()) <= 10 && p.z() >= -10 && p.z() <= 40;
  };
  auto in_l = [&](const Vector3d& p) { return in_foot(p) || in_leg(p); };
  // Surface samples: points on either box's surface that are not inside the other box.
  std::vector<Vector3d> surface;
  const Vector3d foot_centre(0, 0, -25), leg_centre(-25, 0, 15);
  for (const Vector3d& p : boxSurface(Vector3d(80, 20, 30), 5000, false, 21)) {
    const Vector3d q = p + foot_centre;
    if (!(in_leg(q) && q.z() > -10)) surface.push_back(q);
  }
  for (const Vector3d& p : boxSurface(Vector3d(30, 20, 50), 5000, false, 22)) {
    const Vector3d q = p + leg_centre;
    if (!(in_foot(q) && q.z() < -10)) surface.push_back(q);
  }
  const auto model = ObjectModel::fromPoints(surface, ObjectPointKind::kSurface, withGaussians(24));
  ASSERT_TRUE(model.ok()) << model.status().toString();
  for (const IsotropicGaussian& g : model->localGaussians())
    EXPECT_TRUE(in_l(g.mean)) << g.mean.transpose();
  const std::vector<Vector3d> test_points = interiorPoints(Vector3d(40, 10, 40), in_l, 20000, 23);
  EXPECT_GE(coverage(model->localGaussians(), test_points), 0.95);
  const double l_volume = 80.0 * 20 * 30 + 30.0 * 20 * 50;
  EXPECT_LE(overshoot(model->localGaussians(), Vector3d(40, 10, 40), in_l, l_volume), 0.6);
}

TEST(ObjectModelTest, FromPointsIsDeterministic) {
  const std::vector<Vector3d> surface = boxSurface(Vector3d(60, 40, 100), 3000, false, 9);
  const auto a = ObjectModel::fromPoints(surface, ObjectPointKind::kSurface, withGaussians(16, 3));
  const auto b = ObjectModel::fromPoints(surface, ObjectPointKind::kSurface, withGaussians(16, 3));
  const auto c = ObjectModel::fromPoints(surface, ObjectPointKind::kSurface, withGaussians(16, 4));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_TRUE(*a == *b);
  EXPECT_TRUE(*a != *c);
}

TEST(ObjectModelTest, BadPointSetsAreRejectedNamingThePoints) {
  std::vector<Vector3d> few(3, Vector3d(1, 2, 3));
  auto m = ObjectModel::fromPoints(few, ObjectPointKind::kSurface);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("points"), std::string::npos);

  std::vector<Vector3d> same(100, Vector3d(1, 2, 3));
  m = ObjectModel::fromPoints(same, ObjectPointKind::kInterior);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("coincide"), std::string::npos);

  std::vector<Vector3d> bad = interiorPoints(box(10, 10, 10), 100, 1);
  bad[42].y() = std::nan("");
  m = ObjectModel::fromPoints(bad, ObjectPointKind::kSurface);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("points[42]"), std::string::npos);
  bad[42].y() = 3e6;
  m = ObjectModel::fromPoints(bad, ObjectPointKind::kSurface);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("points[42]"), std::string::npos);

  // A voxel size that would make a huge grid is refused, not allocated.
  ObjectFitOptions fine;
  fine.voxel_mm = 0.01;
  m = ObjectModel::fromPoints(interiorPoints(box(500, 500, 500), 100, 1), ObjectPointKind::kSurface,
                              fine);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("voxel_mm"), std::string::npos);
}

// ---- the pose increment ----

Eigen::Matrix3d randomRotation(std::mt19937_64& rng) {
  const Vector3d axis_angle(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  return RigidPose::fromAxisAngle(axis_angle.normalized() * uniform(rng, 0, 3.1), Vector3d::Zero())
      .rotation;
}

TEST(ObjectIncrementTest, JacobianMatchesCentralDifferences) {
  // 25 random states (pose, object point) with translations up to 500 mm and points up to
  // 100 mm from the object's origin. Step 1e-6 (mm, rad); central differences have truncation
  // error ~h²·|p| ≈ 1e-10 and rounding error ~ε·|p|/h ≈ 1e-7, so a tolerance of 1e-5 (mm per
  // unit of δ) is tight against a wrong term (an error in one column would be of order |p|).
  std::mt19937_64 rng(31);
  const double h = 1e-6;
  for (int state = 0; state < 25; ++state) {
    RigidPose pose;
    pose.rotation = randomRotation(rng);
    pose.translation =
        Vector3d(uniform(rng, -500, 500), uniform(rng, -500, 500), uniform(rng, 0, 1000));
    const Vector3d p_object(uniform(rng, -100, 100), uniform(rng, -100, 100),
                            uniform(rng, -100, 100));
    const hotrack::ObjectPointJacobian j = hotrack::incrementJacobian(pose, p_object);
    for (int k = 0; k < hotrack::kObjectDof; ++k) {
      double plus[6] = {0, 0, 0, 0, 0, 0}, minus[6] = {0, 0, 0, 0, 0, 0};
      plus[k] = h;
      minus[k] = -h;
      RigidPose a = pose, b = pose;
      ASSERT_TRUE(hotrack::applyIncrement(&a, plus).ok());
      ASSERT_TRUE(hotrack::applyIncrement(&b, minus).ok());
      const Vector3d numeric = (a * p_object - b * p_object) / (2 * h);
      const Vector3d analytic = j.col(k);
      EXPECT_LT((numeric - analytic).norm(), 1e-5)
          << "state " << state << " parameter " << k << ": numeric " << numeric.transpose()
          << " analytic " << analytic.transpose();
    }
    // The closed form of the brief: [I | −[p − t]×].
    const Vector3d q = pose * p_object - pose.translation;
    Eigen::Matrix3d skew;
    skew << 0, -q.z(), q.y(), q.z(), 0, -q.x(), -q.y(), q.x(), 0;
    EXPECT_TRUE(j.leftCols<3>().isIdentity(0));
    EXPECT_LT((j.rightCols<3>() + skew).norm(), 1e-12);
  }
}

TEST(ObjectIncrementTest, IncrementIsTranslationPlusLeftMultipliedRotation) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20; ++i) {
    RigidPose pose;
    pose.rotation = randomRotation(rng);
    pose.translation = Vector3d(uniform(rng, -100, 100), uniform(rng, -100, 100), 500);
    const double delta[6] = {uniform(rng, -5, 5),     uniform(rng, -5, 5),
                             uniform(rng, -5, 5),     uniform(rng, -0.3, 0.3),
                             uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3)};
    RigidPose moved = pose;
    ASSERT_TRUE(hotrack::applyIncrement(&moved, delta).ok());
    const Vector3d w(delta[3], delta[4], delta[5]);
    const Eigen::Matrix3d expected =
        Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * pose.rotation;
    EXPECT_LT((moved.rotation - expected).norm(), 1e-12);
    EXPECT_LT(
        (moved.translation - pose.translation - Vector3d(delta[0], delta[1], delta[2])).norm(),
        1e-12);
  }
  // A zero increment changes nothing (beyond rounding), and tiny rotations are exact.
  RigidPose pose = RigidPose::fromAxisAngle(Vector3d(0.1, 0.2, 0.3), Vector3d(1, 2, 3));
  RigidPose same = pose;
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  ASSERT_TRUE(hotrack::applyIncrement(&same, zero).ok());
  EXPECT_LT((same.rotation - pose.rotation).norm(), 1e-15);
  const double tiny[6] = {0, 0, 0, 1e-9, 0, 0};
  ASSERT_TRUE(hotrack::applyIncrement(&same, tiny).ok());
  EXPECT_LT((same.rotation -
             Eigen::AngleAxisd(1e-9, Vector3d::UnitX()).toRotationMatrix() * pose.rotation)
                .norm(),
            1e-15);
}

TEST(ObjectIncrementTest, RotationStaysOrthonormalOverManyIncrements) {
  std::mt19937_64 rng(8);
  RigidPose pose;
  for (int i = 0; i < 100000; ++i) {
    const double delta[6] = {
        0, 0, 0, uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2)};
    ASSERT_TRUE(hotrack::applyIncrement(&pose, delta).ok());
  }
  EXPECT_LT((pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity()).norm(),
            1e-12);
  EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-12);
}

TEST(ObjectIncrementTest, BadIncrementsAreRejectedAndLeaveThePose) {
  RigidPose pose = RigidPose::fromAxisAngle(Vector3d(0.1, 0.2, 0.3), Vector3d(1, 2, 3));
  const RigidPose before = pose;
  double delta[6] = {1, 2, 3, 0.1, std::nan(""), 0.1};
  hotrack::Status s = hotrack::applyIncrement(&pose, delta);
  EXPECT_EQ(s.code(), hotrack::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("delta6[4]"), std::string::npos) << s.message();
  delta[4] = 0;
  delta[0] = INFINITY;
  s = hotrack::applyIncrement(&pose, delta);
  EXPECT_NE(s.message().find("delta6[0]"), std::string::npos) << s.message();
  EXPECT_EQ(pose.rotation, before.rotation);
  EXPECT_EQ(pose.translation, before.translation);
  EXPECT_FALSE(hotrack::applyIncrement(nullptr, delta).ok());
  EXPECT_FALSE(hotrack::applyIncrement(&pose, nullptr).ok());
}

// ---- camera frame ----

TEST(ObjectModelTest, GaussiansAndCornersInCameraFollowThePose) {
  const auto model = ObjectModel::fromShape(box(60, 40, 100), withGaussians(12));
  ASSERT_TRUE(model.ok());
  const RigidPose pose = RigidPose::fromAxisAngle(Vector3d(0.4, -0.2, 1.0), Vector3d(10, -30, 600));
  std::vector<IsotropicGaussian> placed;
  placed.reserve(64);
  const IsotropicGaussian* storage = placed.data();
  model->gaussiansInCamera(pose, &placed);
  EXPECT_EQ(placed.data(), storage) << "no reallocation when the capacity suffices";
  ASSERT_EQ(placed.size(), 12u);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const IsotropicGaussian& local = model->localGaussians()[i];
    EXPECT_LT((placed[i].mean - (pose.rotation * local.mean + pose.translation)).norm(), 1e-12);
    EXPECT_EQ(placed[i].sigma, local.sigma);
    EXPECT_EQ(placed[i].weight, local.weight);
  }
  const std::vector<IsotropicGaussian> again = model->gaussiansInCamera(pose);
  ASSERT_EQ(again.size(), placed.size());
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].mean, placed[i].mean);
  const auto corners = model->cornersInCamera(pose);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(corners[i].has_value());
    EXPECT_LT((*corners[i] - pose * *model->localCorners()[i]).norm(), 1e-12);
  }
  // A cylinder has no c1 (docs/sequence-format.md), in any frame.
  const auto cyl = ObjectModel::fromShape(cylinder(70, 120), withGaussians(12));
  ASSERT_TRUE(cyl.ok());
  EXPECT_FALSE(cyl->cornersInCamera(pose)[1].has_value());
  EXPECT_TRUE(cyl->cornersInCamera(pose)[2].has_value());
}

TEST(ObjectModelTest, DefaultModelIsEmpty) {
  const ObjectModel model;
  EXPECT_TRUE(model.empty());
  EXPECT_EQ(model.gaussianCount(), 0);
  EXPECT_TRUE(model.gaussiansInCamera(RigidPose()).empty());
}

}  // namespace

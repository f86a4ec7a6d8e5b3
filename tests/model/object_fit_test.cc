// Tests of the private pieces of the object-model fit (model/object_fit.h): the uniform numbers,
// the interior samplers, the voxel solid recovered from points, k-means edge cases, and the
// principal-axes corners.
#include "model/object_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace {

namespace fit = hotrack::object_fit;
using Eigen::Vector3d;
using hotrack::ObjectPointKind;
using hotrack::ObjectShape;
using hotrack::ObjectShapeSpec;

ObjectShapeSpec shape(ObjectShape s, double a, double b = 0, double c = 0) {
  ObjectShapeSpec spec;
  spec.shape = s;
  spec.size_mm = Vector3d(a, b, c);
  return spec;
}

TEST(ObjectFitTest, Uniform01IsTheTop53BitsOfTheEngine) {
  std::mt19937_64 a(123), b(123);
  double lo = 1, hi = 0, sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = fit::uniform01(a);
    EXPECT_EQ(u, static_cast<double>(b() >> 11) / 9007199254740992.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  std::mt19937_64 c(5);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(fit::uniformIndex(c, 7), 7u);
}

TEST(ObjectFitTest, ShapeSamplesAreInsideAndFillTheShape) {
  for (const ObjectShapeSpec& spec :
       {shape(ObjectShape::kBox, 60, 40, 100), shape(ObjectShape::kCylinder, 70, 120),
        shape(ObjectShape::kSphere, 80)}) {
    std::mt19937_64 rng(1);
    std::vector<Vector3d> samples;
    fit::sampleShapeInterior(spec, 20000, &rng, &samples);
    ASSERT_EQ(samples.size(), 20000u);
    Vector3d mean = Vector3d::Zero(), reach = Vector3d::Zero();
    for (const Vector3d& p : samples) {
      EXPECT_TRUE(fit::insideShape(spec, p));
      mean += p / 20000.0;
      reach = reach.cwiseMax(p.cwiseAbs());
    }
    EXPECT_LT(mean.norm(), 1.5);  // centred
    // Reaches (within 2 %) the bounding box along every axis: the whole shape is sampled.
    const Vector3d half =
        spec.shape == ObjectShape::kBox ? Vector3d(spec.size_mm / 2)
        : spec.shape == ObjectShape::kCylinder
            ? Vector3d(spec.size_mm.x() / 2, spec.size_mm.x() / 2, spec.size_mm.y() / 2)
            : Vector3d::Constant(spec.size_mm.x() / 2);
    for (int a = 0; a < 3; ++a) EXPECT_GT(reach[a], 0.98 * half[a]);
  }
  // insideShape's tolerance.
  const ObjectShapeSpec box = shape(ObjectShape::kBox, 2, 2, 2);
  EXPECT_FALSE(fit::insideShape(box, Vector3d(1.1, 0, 0)));
  EXPECT_TRUE(fit::insideShape(box, Vector3d(1.1, 0, 0), 0.2));
}

std::vector<Vector3d> boxSurface(const Vector3d& size, double step, bool open_bottom) {
  std::vector<Vector3d> out;
  const Vector3d h = size / 2;
  for (double x = -h.x(); x <= h.x() + 1e-9; x += step)
    for (double y = -h.y(); y <= h.y() + 1e-9; y += step)
      for (double z = -h.z(); z <= h.z() + 1e-9; z += step) {
        const bool on_x = std::abs(std::abs(x) - h.x()) < 1e-9;
        const bool on_y = std::abs(std::abs(y) - h.y()) < 1e-9;
        const bool on_z = std::abs(std::abs(z) - h.z()) < 1e-9;
        if (!(on_x || on_y || on_z)) continue;
        if (open_bottom && std::abs(z + h.z()) < 1e-9 && !on_x && !on_y) continue;
        out.emplace_back(x, y, z);
      }
  return out;
}

TEST(ObjectFitTest, AClosedSurfaceIsFilledByTheFloodFill) {
  const std::vector<Vector3d> surface = boxSurface(Vector3d(60, 40, 100), 2.0, false);
  const auto solid = fit::solidFromPoints(surface, ObjectPointKind::kSurface, 0);
  ASSERT_TRUE(solid.ok()) << solid.status().toString();
  EXPECT_FALSE(solid->filled_along_lines);
  EXPECT_TRUE(solid->contains(Vector3d(0, 0, 0)));
  EXPECT_TRUE(solid->contains(Vector3d(25, 15, 45)));
  EXPECT_FALSE(solid->contains(Vector3d(40, 0, 0)));
  // About the box's volume: the voxels the surface crosses add up to one voxel per side.
  const double v = solid->voxelVolumeMm3() / (60.0 * 40 * 100);
  EXPECT_GT(v, 1.0);
  EXPECT_LT(v, 1.0 + 2 * solid->voxel_mm * (1 / 60.0 + 1 / 40.0 + 1 / 100.0) + 0.02);
}

TEST(ObjectFitTest, AnOpenSurfaceIsFilledAlongGridLines) {
  const std::vector<Vector3d> surface = boxSurface(Vector3d(60, 40, 100), 2.0, true);
  const auto solid = fit::solidFromPoints(surface, ObjectPointKind::kSurface, 0);
  ASSERT_TRUE(solid.ok());
  EXPECT_TRUE(solid->filled_along_lines);
  EXPECT_TRUE(solid->contains(Vector3d(0, 0, 0)));
  EXPECT_TRUE(solid->contains(Vector3d(0, 0, -45)));  // near the missing face
  const double v = solid->voxelVolumeMm3() / (60.0 * 40 * 100);
  EXPECT_GT(v, 0.95);
  EXPECT_LT(v, 1.25);
}

TEST(ObjectFitTest, InteriorPointsAreTheirOwnVolume) {
  // A sparse 3 mm lattice of interior points of a 30 mm cube; the closing fills between them.
  std::vector<Vector3d> points;
  for (double x = -15; x <= 15; x += 3)
    for (double y = -15; y <= 15; y += 3)
      for (double z = -15; z <= 15; z += 3) points.emplace_back(x, y, z);
  const auto solid = fit::solidFromPoints(points, ObjectPointKind::kInterior, 0);
  ASSERT_TRUE(solid.ok());
  EXPECT_FALSE(solid->filled_along_lines);
  EXPECT_TRUE(solid->contains(Vector3d(1.4, -1.6, 7.7)));  // between lattice points
  EXPECT_FALSE(solid->contains(Vector3d(30, 0, 0)));
}

TEST(ObjectFitTest, SolidErrorsNameTheirCause) {
  const std::vector<Vector3d> same(10, Vector3d(1, 1, 1));
  auto s = fit::solidFromPoints(same, ObjectPointKind::kSurface, 0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("points"), std::string::npos);
  const std::vector<Vector3d> far = {Vector3d(0, 0, 0), Vector3d(1000, 1000, 1000)};
  s = fit::solidFromPoints(far, ObjectPointKind::kSurface, 1.0);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("voxel_mm"), std::string::npos);
}

TEST(ObjectFitTest, SolidSamplesLieInTheSolid) {
  const auto solid = fit::solidFromPoints(boxSurface(Vector3d(30, 30, 30), 1.5, false),
                                          ObjectPointKind::kSurface, 0);
  ASSERT_TRUE(solid.ok());
  std::mt19937_64 rng(2);
  std::vector<Vector3d> samples;
  fit::sampleSolid(*solid, 5000, &rng, &samples);
  ASSERT_EQ(samples.size(), 5000u);
  for (const Vector3d& p : samples) EXPECT_TRUE(solid->contains(p)) << p.transpose();
}

TEST(ObjectFitTest, KMeansCornerCases) {
  std::mt19937_64 rng(3);
  // As many Gaussians as samples: each sample is a mean; sigmas are the (positive) floor.
  std::vector<Vector3d> four = {Vector3d(0, 0, 0), Vector3d(10, 0, 0), Vector3d(0, 10, 0),
                                Vector3d(0, 0, 10)};
  auto g = fit::fitGaussians(four, 4, 0.98, &rng, {});
  ASSERT_EQ(g.size(), 4u);
  for (const auto& x : g) EXPECT_GT(x.sigma, 0);
  std::vector<Vector3d> means;
  for (const auto& x : g) means.push_back(x.mean);
  for (const Vector3d& p : four)
    EXPECT_NE(std::find(means.begin(), means.end(), p), means.end()) << p.transpose();
  // Coincident samples: no crash, positive sigmas.
  const std::vector<Vector3d> same(50, Vector3d(1, 2, 3));
  g = fit::fitGaussians(same, 5, 0.98, &rng, {});
  ASSERT_EQ(g.size(), 5u);
  for (const auto& x : g) {
    EXPECT_GT(x.sigma, 0);
    EXPECT_EQ(x.mean, Vector3d(1, 2, 3));
  }
  // Two clusters, one Gaussian: the centroid (between them, outside the "object") is moved
  // onto the nearest sample when the inside predicate says so, and sigma still covers.
  std::vector<Vector3d> two;
  for (int i = 0; i < 100; ++i) {
    two.emplace_back(-50 + 0.01 * i, 0, 0);
    two.emplace_back(50 + 0.01 * i, 0, 0);
  }
  auto in_clusters = [](const Vector3d& p) {
    return std::abs(p.x()) >= 49 && std::abs(p.x()) <= 51;
  };
  g = fit::fitGaussians(two, 1, 1.0, &rng, in_clusters);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_TRUE(in_clusters(g[0].mean)) << g[0].mean.transpose();
  EXPECT_GT(g[0].sigma, 99);
  g = fit::fitGaussians(two, 1, 1.0, &rng, {});  // no predicate: the centroid stays
  EXPECT_NEAR(g[0].mean.x(), 0.495, 1e-9);
}

TEST(ObjectFitTest, PrincipalBoxCornersOfAPosedBox) {
  const Vector3d size(100, 60, 30);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const Vector3d t(10, -5, 300);
  std::vector<Vector3d> points;
  for (const Vector3d& p : boxSurface(size, 2.0, false)) points.push_back(r * p + t);
  const auto c = fit::principalBoxCorners(points);
  ASSERT_TRUE(c[0] && c[1] && c[2]);
  // Edge lengths along the principal axes: largest first, middle second.
  EXPECT_NEAR((*c[1] - *c[0]).norm(), 100, 0.5);
  EXPECT_NEAR((*c[2] - *c[0]).norm(), 60, 0.5);
  EXPECT_NEAR((*c[1] - *c[0]).dot(*c[2] - *c[0]), 0, 1e-6);
  // c0 is a corner of the box.
  double best = INFINITY;
  for (int i = 0; i < 8; ++i) {
    const Vector3d corner((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                          (i & 4 ? 0.5 : -0.5) * size.z());
    best = std::min(best, (r * corner + t - *c[0]).norm());
  }
  EXPECT_LT(best, 0.5);
}

}  // namespace

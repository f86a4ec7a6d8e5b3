// SilhouetteTerm (E_f) and the tracker's signed distance image: E_f is 0 while the visible
// object Gaussians project well inside the foreground, grows as the box leaves it, ignores
// Gaussians of weight 0, and its gradient matches central differences on a smooth (linear)
// distance image, where bilinear interpolation has no kinks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "energy/terms.h"
#include "hotrack/energy.h"
#include "hotrack/gradient_check.h"
#include "tracker/silhouette.h"

namespace hotrack {
namespace {

CameraIntrinsics camera() {
  CameraIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = 224.5;
  c.fy = 230.5;
  c.cx = 160;
  c.cy = 120;
  return c;
}

struct Scene {
  HandModel hand = *HandModel::defaultModel(HandSide::kRight, 1.0);
  ObjectModel object;
  std::vector<float> visibility;
  std::vector<float> sdf;
  ScenePose pose;

  explicit Scene(double slope) {
    ObjectShapeSpec box;
    box.shape = ObjectShape::kBox;
    box.size_mm = Eigen::Vector3d(40, 60, 90);
    object = *ObjectModel::fromShape(box);
    visibility.assign(std::size_t(object.gaussianCount()), 1.0f);
    pose.hand.translation = Eigen::Vector3d(0, 0, 500);
    pose.object = RigidPose::fromAxisAngle(Eigen::Vector3d(0.1, 0.2, 0.3),
                                           Eigen::Vector3d(0, 0, 450));
    // s(u, v) = slope · (200 − u): the foreground is everything left of column 200.
    const CameraIntrinsics c = camera();
    sdf.resize(std::size_t(c.width) * c.height);
    for (int v = 0; v < c.height; ++v)
      for (int u = 0; u < c.width; ++u) sdf[std::size_t(v) * c.width + u] = float(slope * (200 - u));
  }

  EnergyInputs inputs() const {
    EnergyInputs in;
    in.hand_model = &hand;
    in.object_model = &object;
    in.object_visibility = visibility.data();
    in.previous = in.before_previous = pose;
    in.silhouette_distance_px = sdf.data();
    in.silhouette_camera = camera();
    return in;
  }
};

// The term's value with the object (or, with `hand`, the hand) moved to x = x_mm.
double energyAt(const Scene& s, double x_mm, bool hand = false) {
  ScenePose p = s.pose;
  (hand ? p.hand.translation : p.object.translation).x() = x_mm;
  SilhouetteTerm object_term;
  HandSilhouetteTerm hand_term;
  EnergyTerm& term = hand ? static_cast<EnergyTerm&>(hand_term) : object_term;
  double e = -1;
  EXPECT_TRUE(term.evaluate(s.inputs(), p, &e, nullptr).ok());
  return e;
}

TEST(SilhouetteTerm, ZeroInsideGrowingOutside) {
  const Scene s(1.0);
  // Column 200 is 80 px right of the centre: x = 80 · 450 / 224.5 ≈ 160 mm at the box's depth.
  EXPECT_EQ(energyAt(s, -100), 0.0);
  const double near_edge = energyAt(s, 120), over = energyAt(s, 160), beyond = energyAt(s, 200);
  EXPECT_GT(over, near_edge);
  EXPECT_GT(beyond, over);
  EXPECT_GT(over, 0.0);
}

TEST(SilhouetteTerm, HiddenGaussiansDoNotCount) {
  Scene s(1.0);
  std::fill(s.visibility.begin(), s.visibility.end(), 0.0f);
  EXPECT_EQ(energyAt(s, 200), 0.0);
}

TEST(SilhouetteTerm, OffWithoutADistanceImage) {
  const Scene s(1.0);
  EnergyInputs in = s.inputs();
  in.silhouette_distance_px = nullptr;
  ScenePose p = s.pose;
  p.object.translation.x() = 200;
  SilhouetteTerm term;
  double e = -1;
  ASSERT_TRUE(term.evaluate(in, p, &e, nullptr).ok());
  EXPECT_EQ(e, 0.0);
}

TEST(SilhouetteTerm, GradientMatchesCentralDifferences) {
  const Scene s(0.5);
  ScenePose p = s.pose;
  p.object.translation.x() = 150;  // partly outside: some Gaussians active, some not
  SilhouetteTerm term;
  GradientCheckOptions o;
  o.tolerance = 1e-5;
  auto report = checkGradient(term, s.inputs(), p, o);
  ASSERT_TRUE(report.ok()) << report.status().toString();
  EXPECT_TRUE(report->passed) << report->summary();
}

// The hand's term: 0 with the hand well inside, growing as it moves out; its gradient (through
// the kinematic chain, all 26 hand DOFs) matches central differences at random poses straddling
// the edge.
double handEnergyAt(const Scene& s, double x_mm) { return energyAt(s, x_mm, true); }

TEST(HandSilhouetteTerm, ZeroInsideGrowingOutside) {
  const Scene s(1.0);
  // Column 200 at the hand's 500 mm: x ≈ 178 mm.
  EXPECT_EQ(handEnergyAt(s, -150), 0.0);
  const double a = handEnergyAt(s, 120), b = handEnergyAt(s, 180), c = handEnergyAt(s, 240);
  EXPECT_GT(b, a);
  EXPECT_GT(c, b);
  EXPECT_GT(b, 0.0);
}

TEST(HandSilhouetteTerm, GradientMatchesCentralDifferences) {
  const Scene s(0.5);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> angle(-0.3, 0.3), x(60, 200);
  HandSilhouetteTerm term;
  GradientCheckOptions o;
  o.tolerance = 1e-5;
  int active = 0;
  for (int k = 0; k < 20; ++k) {
    ScenePose p = s.pose;
    p.hand.translation.x() = x(random);
    p.hand.rotation = Eigen::AngleAxisd(angle(random), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (int a = 0; a < kHandNumAngles; ++a) p.hand.angles[std::size_t(a)] = 0.5 * angle(random) + 0.2;
    double e = 0;
    ASSERT_TRUE(term.evaluate(s.inputs(), p, &e, nullptr).ok());
    active += e > 0 ? 1 : 0;
    auto report = checkGradient(term, s.inputs(), p, o);
    ASSERT_TRUE(report.ok()) << report.status().toString();
    EXPECT_TRUE(report->passed) << "state " << k << ": " << report->summary();
  }
  EXPECT_GE(active, 10);
}

TEST(ForegroundSignedDistance, PositiveInsideNegativeOutside) {
  const int w = 40, h = 30;
  std::vector<float> hand(std::size_t(w * h), 0.0f), object(std::size_t(w * h), 0.0f), sdf,
      scratch;
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) (x < 15 ? hand : object)[std::size_t(y * w + x)] = 400.0f;
  internal::foregroundSignedDistance(hand.data(), object.data(), w, h, PixelRect{}, &scratch,
                                     &sdf);
  ASSERT_EQ(sdf.size(), std::size_t(w * h));
  EXPECT_FLOAT_EQ(sdf[std::size_t(10 * w + 10)], 0.5f);   // a corner of the square, inside
  EXPECT_FLOAT_EQ(sdf[std::size_t(15 * w + 9)], -0.5f);   // just left of it
  EXPECT_FLOAT_EQ(sdf[std::size_t(15 * w + 14)], 4.5f);   // the hand–object seam is inside
  EXPECT_FLOAT_EQ(sdf[std::size_t(15 * w + 25)], -5.5f);  // six columns right of it
  EXPECT_LT(sdf[0], -10.0f);
}

// Over the segmentation's region grown by 24 px the values are those of the whole image; beyond
// it they keep falling with the distance, close to the whole image's (both are chamfer-like).
TEST(ForegroundSignedDistance, TheRegionGivesTheWholeImagesValuesNearTheForeground) {
  const int w = 160, h = 120;
  std::vector<float> hand(std::size_t(w * h), 0.0f), object(std::size_t(w * h), 0.0f), full,
      part, scratch;
  for (int y = 50; y < 62; ++y)
    for (int x = 70; x < 84; ++x) hand[std::size_t(y * w + x)] = 500.0f;
  const PixelRect roi{62, 42, 30, 28};  // the square's box grown by 8, as the segmentation's
  internal::foregroundSignedDistance(hand.data(), object.data(), w, h, PixelRect{}, &scratch,
                                     &full);
  internal::foregroundSignedDistance(hand.data(), object.data(), w, h, roi, &scratch, &part);
  ASSERT_EQ(part.size(), full.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y * w + x);
      const bool near = x >= 38 && x < 116 && y >= 18 && y < 94;
      if (near) {
        ASSERT_EQ(part[i], full[i]) << x << ", " << y;
      } else {
        ASSERT_LT(part[i], -20.0f) << x << ", " << y;
        ASSERT_NEAR(part[i], full[i], 0.1 * std::abs(full[i])) << x << ", " << y;
      }
    }
  }
  EXPECT_LT(part[0], part[std::size_t(20 * w + 20)]);  // falling away from the region
}

}  // namespace
}  // namespace hotrack

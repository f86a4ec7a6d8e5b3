// Tests of the error measure (hotrack/eval.h) on hand-worked values; the arithmetic is in the
// comments. Millimetres throughout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "hotrack/eval.h"
#include "hotrack/pose.h"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using hotrack::AnnotatedPoints;
using hotrack::FrameOutcome;
using hotrack::ObjectShape;
using hotrack::ObjectShapeSpec;
using hotrack::PartOutcome;
using hotrack::RigidPose;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-9;

ObjectShapeSpec shape(ObjectShape s, double x, double y = 0, double z = 0) {
  ObjectShapeSpec spec;
  spec.shape = s;
  spec.size_mm = Vector3d(x, y, z);
  return spec;
}

// The box of the format's example: a = 60, b = 40, c = 100, so in its own frame
// c0 = (-30,-20,-50), c1 = (30,-20,-50), c2 = (-30,20,-50).
const ObjectShapeSpec kBox = shape(ObjectShape::kBox, 60, 40, 100);

AnnotatedPoints row(std::int64_t frame) {
  AnnotatedPoints r;
  r.frame = frame;
  return r;
}

/// Sets every corner the shape defines to pose · (g · local corner).
void setCorners(AnnotatedPoints& r, const ObjectShapeSpec& spec, const RigidPose& pose,
                const Matrix3d& g = Matrix3d::Identity()) {
  const auto local = hotrack::objectCornersLocal(spec);
  for (int k = 0; k < hotrack::kNumCorners; ++k)
    if (local[k]) r.corners[k] = pose * Vector3d(g * *local[k]);
}

RigidPose at(const Vector3d& t) { return RigidPose::fromAxisAngle(Vector3d::Zero(), t); }

Matrix3d rotation(const Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// The value, or NaN when absent (so that any comparison with it fails).
double mm(const std::optional<double>& value) {
  return value ? *value : std::numeric_limits<double>::quiet_NaN();
}

hotrack::FrameError evaluate(const AnnotatedPoints& est, const AnnotatedPoints& truth,
                             const ObjectShapeSpec& spec) {
  auto result = hotrack::evaluateFrame(est, truth, spec);
  EXPECT_TRUE(result.ok()) << result.status().toString();
  return result.ok() ? *result : hotrack::FrameError();
}

// ---- symmetries ----

TEST(ObjectSymmetries, CountsPerShapeIdentityFirst) {
  EXPECT_EQ(hotrack::objectSymmetries(kBox).size(), 4u);  // identity + 3 half-turns
  EXPECT_EQ(hotrack::objectSymmetries(shape(ObjectShape::kBox, 50, 50, 80)).size(), 8u);  // D4
  EXPECT_EQ(hotrack::objectSymmetries(shape(ObjectShape::kBox, 50, 80, 50)).size(), 8u);
  EXPECT_EQ(hotrack::objectSymmetries(shape(ObjectShape::kBox, 50, 50, 50)).size(), 24u);
  EXPECT_EQ(hotrack::objectSymmetries(shape(ObjectShape::kCylinder, 30, 80)).size(), 2u);
  EXPECT_EQ(hotrack::objectSymmetries(shape(ObjectShape::kSphere, 30)).size(), 1u);
  EXPECT_EQ(hotrack::objectSymmetries(ObjectShapeSpec()).size(), 1u);
  for (const ObjectShapeSpec& spec :
       {kBox, shape(ObjectShape::kBox, 50, 50, 50), shape(ObjectShape::kCylinder, 30, 80)})
    EXPECT_TRUE(hotrack::objectSymmetries(spec).front().isIdentity(0));
}

TEST(ObjectSymmetries, AreDistinctProperRotationsKeepingTheSize) {
  for (const ObjectShapeSpec& spec :
       {kBox, shape(ObjectShape::kBox, 50, 50, 80), shape(ObjectShape::kBox, 50, 50, 50)}) {
    const auto syms = hotrack::objectSymmetries(spec);
    std::set<std::vector<double>> seen;
    for (const Matrix3d& g : syms) {
      EXPECT_NEAR(g.determinant(), 1.0, kTol);
      EXPECT_TRUE((g * g.transpose()).isIdentity(kTol));
      // |g| · size == size: the box maps onto itself.
      EXPECT_TRUE((g.cwiseAbs() * spec.size_mm).isApprox(spec.size_mm));
      seen.insert(std::vector<double>(g.data(), g.data() + 9));
    }
    EXPECT_EQ(seen.size(), syms.size());
  }
  // Three different edges: exactly diag(1,-1,-1), diag(-1,1,-1), diag(-1,-1,1) after identity.
  const auto syms = hotrack::objectSymmetries(kBox);
  EXPECT_TRUE(syms[1].isApprox(Matrix3d(Vector3d(1, -1, -1).asDiagonal())));
  EXPECT_TRUE(syms[2].isApprox(Matrix3d(Vector3d(-1, 1, -1).asDiagonal())));
  EXPECT_TRUE(syms[3].isApprox(Matrix3d(Vector3d(-1, -1, 1).asDiagonal())));
}

// ---- fingertips and the combined error ----

TEST(EvaluateFrame, FingertipsMeanOverAnnotatedOnly) {
  AnnotatedPoints truth = row(3), est = row(3);
  truth.fingertips[0] = Vector3d(10, 20, 500);
  truth.fingertips[1] = Vector3d(0, 0, 400);
  // thumb off by (3,4,0): 5; index off by (0,0,10): 10; mean (5 + 10) / 2 = 7.5.
  est.fingertips[0] = Vector3d(13, 24, 500);
  est.fingertips[1] = Vector3d(0, 0, 410);
  // Middle, ring, little are empty in the truth: left out, however far off the estimate is.
  for (int i = 2; i < 5; ++i) est.fingertips[i] = Vector3d(1000, 1000, 1000);
  const auto e = evaluate(est, truth, kBox);
  EXPECT_EQ(e.frame, 3);
  EXPECT_EQ(e.outcome, FrameOutcome::kEvaluated);
  EXPECT_EQ(e.annotated_fingertips, 2);
  EXPECT_EQ(e.fingertips, PartOutcome::kScored);
  ASSERT_TRUE(e.fingertips_mm.has_value());
  EXPECT_NEAR(mm(e.fingertips_mm), 7.5, kTol);
  // No corners annotated: absent; combined = the fingertips alone.
  EXPECT_EQ(e.corners, PartOutcome::kNotAnnotated);
  EXPECT_FALSE(e.corners_mm.has_value());
  EXPECT_EQ(e.annotated_corners, 0);
  ASSERT_TRUE(e.combined_mm.has_value());
  EXPECT_NEAR(mm(e.combined_mm), 7.5, kTol);
}

TEST(EvaluateFrame, CombinedIsMeanOverAllPointsNotMeanOfMeans) {
  AnnotatedPoints truth = row(0), est = row(0);
  truth.fingertips[0] = Vector3d(0, 0, 400);
  truth.fingertips[4] = Vector3d(50, 0, 400);
  est.fingertips[0] = Vector3d(3, 4, 400);   // 5
  est.fingertips[4] = Vector3d(50, 0, 410);  // 10
  setCorners(truth, kBox, at(Vector3d(0, 0, 500)));
  setCorners(est, kBox, at(Vector3d(2, 0, 500)));  // every corner off by 2
  const auto e = evaluate(est, truth, kBox);
  EXPECT_NEAR(mm(e.fingertips_mm), 7.5, kTol);  // (5 + 10) / 2
  EXPECT_NEAR(mm(e.corners_mm), 2.0, kTol);     // (2 + 2 + 2) / 3, identity
  EXPECT_EQ(e.corner_symmetry, 0);
  EXPECT_EQ(e.annotated_corners, 3);
  // (5 + 10 + 2 + 2 + 2) / 5 = 21 / 5 = 4.2, not (7.5 + 2) / 2 = 4.75.
  EXPECT_NEAR(mm(e.combined_mm), 4.2, kTol);
  EXPECT_EQ(e.combined, PartOutcome::kScored);
}

TEST(EvaluateFrame, MissingOrNonFiniteEstimatePointIsMissingEstimate) {
  AnnotatedPoints truth = row(0), est = row(0);
  truth.fingertips[0] = Vector3d(0, 0, 400);
  truth.fingertips[1] = Vector3d(10, 0, 400);
  est.fingertips[0] = Vector3d(0, 0, 401);  // thumb present; index missing
  setCorners(truth, kBox, at(Vector3d(0, 0, 500)));
  setCorners(est, kBox, at(Vector3d(0, 0, 503)));  // corners off by 3
  auto e = evaluate(est, truth, kBox);
  EXPECT_EQ(e.outcome, FrameOutcome::kEvaluated);
  EXPECT_EQ(e.fingertips, PartOutcome::kMissingEstimate);
  EXPECT_FALSE(e.fingertips_mm.has_value());  // not the thumb's 1 mm alone
  EXPECT_EQ(e.combined, PartOutcome::kMissingEstimate);
  EXPECT_FALSE(e.combined_mm.has_value());
  EXPECT_EQ(e.corners, PartOutcome::kScored);  // the other part is still scored
  EXPECT_NEAR(mm(e.corners_mm), 3.0, kTol);

  // A NaN estimate counts as missing, for corners too.
  est.fingertips[1] = Vector3d(10, 0, 400);
  est.corners[2] = Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  e = evaluate(est, truth, kBox);
  EXPECT_EQ(e.fingertips, PartOutcome::kScored);
  EXPECT_NEAR(mm(e.fingertips_mm), 0.5, kTol);  // (1 + 0) / 2
  EXPECT_EQ(e.corners, PartOutcome::kMissingEstimate);
  EXPECT_FALSE(e.corners_mm.has_value());
  EXPECT_EQ(e.combined, PartOutcome::kMissingEstimate);

  // A missing estimate where the truth is empty does not matter.
  truth.corners[2].reset();
  e = evaluate(est, truth, kBox);
  EXPECT_EQ(e.corners, PartOutcome::kScored);
  EXPECT_NEAR(mm(e.corners_mm), 3.0, kTol);
  EXPECT_NEAR(mm(e.combined_mm), 1.75, kTol);  // (1 + 0 + 3 + 3) / 4 = 7 / 4
}

// ---- box symmetries ----

TEST(EvaluateFrame, BoxHalfTurnsAboutEachAxisScoreZero) {
  const RigidPose pose = RigidPose::fromAxisAngle(Vector3d(0.3, -0.5, 0.2), Vector3d(15, -40, 600));
  const Vector3d axes[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  for (int a = 0; a < 3; ++a) {
    SCOPED_TRACE(a);
    AnnotatedPoints truth = row(0), est = row(0);
    setCorners(truth, kBox, pose);
    setCorners(est, kBox, pose, rotation(axes[a], kPi));
    const auto e = evaluate(est, truth, kBox);
    ASSERT_TRUE(e.corners_mm.has_value());
    EXPECT_NEAR(mm(e.corners_mm), 0.0, 1e-9);
    EXPECT_EQ(e.corner_symmetry, a + 1);  // diag(1,-1,-1), diag(-1,1,-1), diag(-1,-1,1)
    EXPECT_NEAR(mm(e.combined_mm), 0.0, 1e-9);
  }
}

TEST(EvaluateFrame, WithoutSymmetriesTheHalfTurnIsFarOff) {
  // Half-turn about z at the origin pose + (0,0,500): estimated c0 = (30,20,-50) local, so
  // each corner is off by |(±60, ±40, 0)| = sqrt(3600 + 1600) = sqrt(5200) = 72.111.
  // Shape "none" scores corners as given: this is what the symmetry saves.
  AnnotatedPoints truth = row(0), est = row(0);
  setCorners(truth, kBox, at(Vector3d(0, 0, 500)));
  setCorners(est, kBox, at(Vector3d(0, 0, 500)), rotation(Vector3d::UnitZ(), kPi));
  EXPECT_NEAR(mm(evaluate(est, truth, ObjectShapeSpec()).corners_mm), std::sqrt(5200.0), 1e-9);
  EXPECT_NEAR(mm(evaluate(est, truth, kBox).corners_mm), 0.0, 1e-9);
}

TEST(EvaluateFrame, BoxQuarterTurnIsNotASymmetry) {
  // 90° about z of the 60×40×100 box at pose (I, (0,0,500)); in the box frame the estimate of
  // corner k is Rz90·g·ck, Rz90 (x,y,z) -> (-y,x,z):
  //  g = I:      c0 (20,-30,-50) vs (-30,-20,-50): (50,-10,0) -> sqrt(2600) = 50.990
  //              c1 (20,30,-50) vs (30,-20,-50): (-10,50,0) -> sqrt(2600); c2 likewise.
  //  g = Rx180:  (10,-10,100), (-50,50,100), (50,-50,100): (100.995 + 2·122.474) / 3 = 115.31
  //  g = Ry180:  (50,50,100), (-10,-10,100), (10,10,100): (122.474 + 2·100.995) / 3 = 108.15
  //  g = Rz180:  (10,50,0), (-50,-10,0), (50,10,0): sqrt(2600) each -> ties with the identity.
  // Smallest: sqrt(2600) = 50.990, with the identity (lower index wins a tie).
  AnnotatedPoints truth = row(0), est = row(0);
  setCorners(truth, kBox, at(Vector3d(0, 0, 500)));
  setCorners(est, kBox, at(Vector3d(0, 0, 500)), rotation(Vector3d::UnitZ(), kPi / 2));
  const auto e = evaluate(est, truth, kBox);
  EXPECT_NEAR(mm(e.corners_mm), std::sqrt(2600.0), 1e-9);
  EXPECT_EQ(e.corner_symmetry, 0);
}

TEST(EvaluateFrame, CubeQuarterTurnAndDiagonalTurnScoreZero) {
  const ObjectShapeSpec cube = shape(ObjectShape::kBox, 50, 50, 50);
  const RigidPose pose = RigidPose::fromAxisAngle(Vector3d(-0.4, 0.1, 0.7), Vector3d(5, 5, 450));
  for (const Matrix3d& g :
       {rotation(Vector3d::UnitZ(), kPi / 2), rotation(Vector3d::UnitX(), -kPi / 2),
        rotation(Vector3d(1, 1, 1), 2 * kPi / 3)}) {
    AnnotatedPoints truth = row(0), est = row(0);
    setCorners(truth, cube, pose);
    setCorners(est, cube, pose, g);
    EXPECT_NEAR(mm(evaluate(est, truth, cube).corners_mm), 0.0, 1e-9);
    // The 60×40×100 box does not have these symmetries.
    AnnotatedPoints truth_box = row(0), est_box = row(0);
    setCorners(truth_box, kBox, pose);
    setCorners(est_box, kBox, pose, g);
    EXPECT_GT(mm(evaluate(est_box, truth_box, kBox).corners_mm), 10.0);
  }
}

TEST(EvaluateFrame, SquarePrismQuarterTurnAboutItsSquareAxisOnly) {
  const ObjectShapeSpec prism = shape(ObjectShape::kBox, 50, 50, 80);
  AnnotatedPoints truth = row(0), est = row(0);
  setCorners(truth, prism, at(Vector3d(0, 0, 500)));
  setCorners(est, prism, at(Vector3d(0, 0, 500)), rotation(Vector3d::UnitZ(), kPi / 2));
  EXPECT_NEAR(mm(evaluate(est, truth, prism).corners_mm), 0.0, 1e-9);
  setCorners(est, prism, at(Vector3d(0, 0, 500)), rotation(Vector3d::UnitX(), kPi / 2));
  EXPECT_GT(mm(evaluate(est, truth, prism).corners_mm), 10.0);
}

TEST(EvaluateFrame, IdentityUsesTheEstimatedCornersAsGiven) {
  // A non-rigid estimate (|c1 - c0| = 70, not a = 60) equal to the truth: error exactly 0,
  // which a rebuilt frame (c1 = c0 + 60·x) would not give.
  AnnotatedPoints truth = row(0);
  truth.corners[0] = Vector3d(0, 0, 500);
  truth.corners[1] = Vector3d(70, 0, 500);
  truth.corners[2] = Vector3d(0, 40, 500);
  const auto e = evaluate(truth, truth, kBox);
  EXPECT_EQ(mm(e.corners_mm), 0.0);
  EXPECT_EQ(e.corner_symmetry, 0);
}

TEST(EvaluateFrame, OnlyAnnotatedCornersAndOneSymmetryPerFrame) {
  // Truth c0 only, box half-turned about z: the half-turn maps the estimate back exactly.
  const RigidPose pose = RigidPose::fromAxisAngle(Vector3d(0.2, 0.2, 0), Vector3d(0, 0, 500));
  AnnotatedPoints truth = row(0), est = row(0);
  setCorners(truth, kBox, pose);
  truth.corners[1].reset();
  truth.corners[2].reset();
  setCorners(est, kBox, pose, rotation(Vector3d::UnitZ(), kPi));
  const auto e = evaluate(est, truth, kBox);
  EXPECT_EQ(e.annotated_corners, 1);
  EXPECT_NEAR(mm(e.corners_mm), 0.0, 1e-9);
}

// ---- cylinder and sphere ----

TEST(EvaluateFrame, CylinderEndSwapScoresZero) {
  // Diameter 30, height 80: c0 = (0,0,-40), c2 = (0,0,40); at (0,0,500) the truth is
  // c0 = (0,0,460), c2 = (0,0,540). The estimate swaps the ends: identity (80 + 80) / 2 = 80,
  // half-turn 0.
  const ObjectShapeSpec cyl = shape(ObjectShape::kCylinder, 30, 80);
  AnnotatedPoints truth = row(0), est = row(0);
  truth.corners[0] = Vector3d(0, 0, 460);
  truth.corners[2] = Vector3d(0, 0, 540);
  truth.corners[1] = Vector3d(99, 99, 99);  // c1 is unused by a cylinder: ignored
  est.corners[0] = Vector3d(0, 0, 540);
  est.corners[2] = Vector3d(0, 0, 460);
  const auto e = evaluate(est, truth, cyl);
  EXPECT_EQ(e.annotated_corners, 2);
  EXPECT_EQ(e.corners, PartOutcome::kScored);  // no estimate c1 needed
  EXPECT_NEAR(mm(e.corners_mm), 0.0, 1e-9);
  EXPECT_EQ(e.corner_symmetry, 1);
  // Without symmetries (shape "none", which scores every annotated corner): (80 + 80) / 2.
  truth.corners[1].reset();
  EXPECT_NEAR(mm(evaluate(est, truth, ObjectShapeSpec()).corners_mm), 80.0, 1e-9);
}

TEST(EvaluateFrame, CylinderTiltedEndSwap) {
  const ObjectShapeSpec cyl = shape(ObjectShape::kCylinder, 30, 80);
  const RigidPose pose = RigidPose::fromAxisAngle(Vector3d(0.9, -0.3, 0.1), Vector3d(20, 0, 500));
  AnnotatedPoints truth = row(0), est = row(0);
  setCorners(truth, cyl, pose);
  setCorners(est, cyl, pose, rotation(Vector3d::UnitY(), kPi));
  EXPECT_NEAR(mm(evaluate(est, truth, cyl).corners_mm), 0.0, 1e-9);
}

TEST(EvaluateFrame, SphereUsesCentreOnly) {
  // c0 off by (3,4,0): 5. c1 and c2 are not used by a sphere, even when annotated, and an
  // estimate without them is not "missing".
  const ObjectShapeSpec sphere = shape(ObjectShape::kSphere, 70);
  AnnotatedPoints truth = row(0), est = row(0);
  truth.corners[0] = Vector3d(0, 0, 500);
  truth.corners[1] = Vector3d(35, 0, 500);
  truth.corners[2] = Vector3d(0, 35, 500);
  est.corners[0] = Vector3d(3, 4, 500);
  const auto e = evaluate(est, truth, sphere);
  EXPECT_EQ(e.annotated_corners, 1);
  EXPECT_EQ(e.corners, PartOutcome::kScored);
  EXPECT_NEAR(mm(e.corners_mm), 5.0, kTol);
  EXPECT_NEAR(mm(e.combined_mm), 5.0, kTol);
}

// ---- degenerate estimates ----

TEST(EvaluateFrame, CoincidentBoxCornersUseIdentityWithoutNaN) {
  // Truth at (I, (0,0,500)): c0 = (-30,-20,450), c1 = (30,-20,450), c2 = (-30,20,450); all
  // estimated corners at (0,0,500): each off by |(±30, ±20, 50)| = sqrt(900+400+2500) =
  // sqrt(3800) = 61.644.
  AnnotatedPoints truth = row(0), est = row(0);
  setCorners(truth, kBox, at(Vector3d(0, 0, 500)));
  for (auto& c : est.corners) c = Vector3d(0, 0, 500);
  const auto e = evaluate(est, truth, kBox);
  ASSERT_TRUE(e.corners_mm.has_value());
  EXPECT_TRUE(std::isfinite(mm(e.corners_mm)));
  EXPECT_NEAR(mm(e.corners_mm), std::sqrt(3800.0), 1e-9);
  EXPECT_EQ(e.corner_symmetry, 0);
}

TEST(EvaluateFrame, CollinearBoxCornersUseIdentity) {
  // Estimate c0, c1 right, c2 = (90,-20,450) on the line c0-c1: identity only,
  // (0 + 0 + |(120,-40,0)|) / 3 = sqrt(16000) / 3 = 42.164.
  AnnotatedPoints truth = row(0), est = row(0);
  setCorners(truth, kBox, at(Vector3d(0, 0, 500)));
  est.corners = truth.corners;
  est.corners[2] = Vector3d(90, -20, 450);
  const auto e = evaluate(est, truth, kBox);
  EXPECT_NEAR(mm(e.corners_mm), std::sqrt(16000.0) / 3, 1e-9);
  EXPECT_EQ(e.corner_symmetry, 0);
}

TEST(EvaluateFrame, CoincidentCylinderEndsUseIdentity) {
  // Truth ends (0,0,460) and (0,0,540), both estimated at (0,0,500): (40 + 40) / 2 = 40.
  const ObjectShapeSpec cyl = shape(ObjectShape::kCylinder, 30, 80);
  AnnotatedPoints truth = row(0), est = row(0);
  truth.corners[0] = Vector3d(0, 0, 460);
  truth.corners[2] = Vector3d(0, 0, 540);
  est.corners[0] = est.corners[2] = Vector3d(0, 0, 500);
  const auto e = evaluate(est, truth, cyl);
  EXPECT_NEAR(mm(e.corners_mm), 40.0, 1e-9);
  EXPECT_EQ(e.corner_symmetry, 0);
}

TEST(EvaluateFrame, BoxEstimateMissingUnannotatedCornerUsesIdentity) {
  // Truth has c0 only; the estimate lacks c1 (not needed for the identity): scored, identity.
  AnnotatedPoints truth = row(0), est = row(0);
  truth.corners[0] = Vector3d(0, 0, 500);
  est.corners[0] = Vector3d(0, 0, 506);
  est.corners[2] = Vector3d(0, 40, 506);
  const auto e = evaluate(est, truth, kBox);
  EXPECT_EQ(e.corners, PartOutcome::kScored);
  EXPECT_NEAR(mm(e.corners_mm), 6.0, kTol);
}

// ---- argument errors ----

TEST(EvaluateFrame, RejectsBadArguments) {
  AnnotatedPoints truth = row(4), est = row(5);
  auto r = hotrack::evaluateFrame(est, truth, kBox);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), hotrack::StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("frame 5"), std::string::npos) << r.status().message();

  est.frame = 4;
  r = hotrack::evaluateFrame(est, truth, shape(ObjectShape::kBox, 60, 0, 100));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("size_mm[1]"), std::string::npos) << r.status().message();

  truth.fingertips[2] = Vector3d(0, std::numeric_limits<double>::infinity(), 0);
  r = hotrack::evaluateFrame(est, truth, kBox);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("middle"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("frame 4"), std::string::npos) << r.status().message();
}

TEST(EvaluateFrame, NoAnnotationAtAll) {
  AnnotatedPoints truth = row(0), est = row(0);
  est.fingertips[0] = Vector3d(1, 2, 3);
  const auto e = evaluate(est, truth, kBox);
  EXPECT_EQ(e.outcome, FrameOutcome::kNoAnnotation);
  EXPECT_FALSE(e.fingertips_mm || e.corners_mm || e.combined_mm);
  EXPECT_EQ(e.combined, PartOutcome::kNotAnnotated);
}

// ---- sequences ----

// Box at (I, (10,20,500)), integer coordinates so every distance below is exact.
//  frame 0: thumb off (2,0,0) -> 2; corners off (1,0,0)  -> 1; combined (2 + 3·1) / 4 = 1.25
//  frame 1: thumb off (0,4,0) -> 4; corners off (0,0,4)  -> 4; combined (4 + 3·4) / 4 = 4
//  frame 2: thumb off (0,0,9) -> 9; corners off (7,0,0)  -> 7; combined (9 + 3·7) / 4 = 7.5
//  frame 3: truth empty (estimate present)                -> skipped
//  frame 4: truth thumb, no estimate row                  -> missing estimate row
//  frame 7: estimate only                                 -> unmatched, ignored
// Estimate rows are given in reverse order: matching is by frame number.
struct SequenceData {
  std::vector<AnnotatedPoints> estimate, truth;
};

SequenceData threeFrames() {
  SequenceData d;
  const Vector3d tip(0, 0, 400);
  const Vector3d tip_off[3] = {Vector3d(2, 0, 0), Vector3d(0, 4, 0), Vector3d(0, 0, 9)};
  const Vector3d corner_off[3] = {Vector3d(1, 0, 0), Vector3d(0, 0, 4), Vector3d(7, 0, 0)};
  const Vector3d t(10, 20, 500);
  for (int f = 0; f < 3; ++f) {
    AnnotatedPoints truth = row(f), est = row(f);
    truth.fingertips[0] = tip;
    est.fingertips[0] = tip + tip_off[f];
    setCorners(truth, kBox, at(t));
    setCorners(est, kBox, at(t + corner_off[f]));
    d.truth.push_back(truth);
    d.estimate.push_back(est);
  }
  d.truth.push_back(row(3));
  AnnotatedPoints est3 = row(3);
  est3.fingertips[0] = tip;
  d.estimate.push_back(est3);
  AnnotatedPoints truth4 = row(4);
  truth4.fingertips[0] = tip;
  d.truth.push_back(truth4);
  d.estimate.push_back(row(7));
  std::reverse(d.estimate.begin(), d.estimate.end());
  return d;
}

TEST(EvaluateSequence, MeansStdCountsByHand) {
  const SequenceData d = threeFrames();
  const auto r = hotrack::evaluateSequence(d.estimate, d.truth, kBox);
  ASSERT_TRUE(r.ok()) << r.status().toString();
  const hotrack::SequenceEvaluation& ev = *r;
  EXPECT_EQ(ev.truth_rows, 5);
  EXPECT_EQ(ev.evaluated_frames, 3);
  EXPECT_EQ(ev.skipped_frames, 1);
  EXPECT_EQ(ev.missing_estimate_rows, 1);
  EXPECT_EQ(ev.unmatched_estimate_rows, 1);
  ASSERT_EQ(ev.frames.size(), 5u);
  EXPECT_EQ(ev.frames[3].outcome, FrameOutcome::kNoAnnotation);
  EXPECT_EQ(ev.frames[4].outcome, FrameOutcome::kMissingEstimateRow);
  EXPECT_EQ(ev.frames[4].fingertips, PartOutcome::kMissingEstimate);
  EXPECT_EQ(ev.frames[4].corners, PartOutcome::kNotAnnotated);
  EXPECT_EQ(ev.frames[4].combined, PartOutcome::kMissingEstimate);
  EXPECT_EQ(mm(ev.frames[0].combined_mm), 1.25);
  EXPECT_EQ(mm(ev.frames[2].combined_mm), 7.5);

  // Fingertips 2, 4, 9: mean 15/3 = 5; deviations -3, -1, 4 -> (9+1+16)/3 = 26/3 -> 2.944.
  EXPECT_EQ(ev.fingertips.scored_frames, 3);
  EXPECT_EQ(ev.fingertips.missing_estimate_frames, 1);  // frame 4
  EXPECT_NEAR(mm(ev.fingertips.mean_mm), 5.0, kTol);
  EXPECT_NEAR(mm(ev.fingertips.stddev_mm), std::sqrt(26.0 / 3), kTol);
  // Corners 1, 4, 7: mean 4; deviations -3, 0, 3 -> 18/3 = 6 -> 2.449.
  EXPECT_EQ(ev.corners.scored_frames, 3);
  EXPECT_EQ(ev.corners.missing_estimate_frames, 0);
  EXPECT_NEAR(mm(ev.corners.mean_mm), 4.0, kTol);
  EXPECT_NEAR(mm(ev.corners.stddev_mm), std::sqrt(6.0), kTol);
  // Combined 1.25, 4, 7.5: mean 12.75/3 = 4.25; deviations -3, -0.25, 3.25 ->
  // (9 + 0.0625 + 10.5625)/3 = 19.625/3 -> 2.5577.
  EXPECT_EQ(ev.combined.scored_frames, 3);
  EXPECT_EQ(ev.combined.missing_estimate_frames, 1);
  EXPECT_NEAR(mm(ev.combined.mean_mm), 4.25, kTol);
  EXPECT_NEAR(mm(ev.combined.stddev_mm), std::sqrt(19.625 / 3), kTol);
}

TEST(EvaluateSequence, CurveIsFractionAtOrUnderThreshold) {
  const SequenceData d = threeFrames();
  hotrack::EvaluationOptions options;
  options.thresholds_mm = {0, 1.2, 1.25, 4, 7.49, 7.5, 100};
  const auto r = hotrack::evaluateSequence(d.estimate, d.truth, kBox, options);
  ASSERT_TRUE(r.ok()) << r.status().toString();
  // Combined errors 1.25, 4, 7.5 and one missing row: denominator 3 + 1 = 4; "<=" counts a
  // frame exactly at the threshold; the missing frame is never under.
  const int under[] = {0, 0, 1, 2, 2, 3, 3};
  ASSERT_EQ(r->curve.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(r->curve[i].threshold_mm, options.thresholds_mm[i]);
    EXPECT_EQ(r->curve[i].frames_under, under[i]);
    EXPECT_EQ(r->curve[i].frames_total, 4);
    EXPECT_DOUBLE_EQ(r->curve[i].fraction, under[i] / 4.0);
  }
}

TEST(EvaluateSequence, DefaultCurveIsZeroToHundredStepOne) {
  const std::vector<double> t = hotrack::defaultErrorThresholds();
  ASSERT_EQ(t.size(), 101u);
  for (int i = 0; i <= 100; ++i) EXPECT_EQ(t[i], i);
  const SequenceData d = threeFrames();
  const auto r = hotrack::evaluateSequence(d.estimate, d.truth, kBox);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->curve.size(), 101u);
  EXPECT_EQ(r->curve[1].frames_under, 0);  // 1.25 > 1
  EXPECT_EQ(r->curve[2].frames_under, 1);
  EXPECT_EQ(r->curve[7].frames_under, 2);  // 7.5 > 7
  EXPECT_EQ(r->curve[8].frames_under, 3);
  EXPECT_DOUBLE_EQ(r->curve[100].fraction, 0.75);
}

TEST(EvaluateSequence, MissingEstimatePointsCountAgainstTheCurve) {
  // Frame 0 scored 3 (thumb off (0,0,3)); frame 1's estimate lacks its annotated thumb.
  std::vector<AnnotatedPoints> truth = {row(0), row(1)}, est = {row(0), row(1)};
  truth[0].fingertips[0] = truth[1].fingertips[0] = Vector3d(0, 0, 400);
  est[0].fingertips[0] = Vector3d(0, 0, 403);
  est[1].fingertips[1] = Vector3d(0, 0, 400);
  hotrack::EvaluationOptions options;
  options.thresholds_mm = {50};
  const auto r = hotrack::evaluateSequence(est, truth, kBox, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->evaluated_frames, 2);
  EXPECT_EQ(r->missing_estimate_rows, 0);
  EXPECT_EQ(r->fingertips.scored_frames, 1);
  EXPECT_EQ(r->fingertips.missing_estimate_frames, 1);
  EXPECT_NEAR(mm(r->fingertips.mean_mm), 3.0, kTol);
  EXPECT_EQ(mm(r->fingertips.stddev_mm), 0.0);  // one frame
  EXPECT_EQ(r->curve[0].frames_under, 1);
  EXPECT_EQ(r->curve[0].frames_total, 2);
  EXPECT_DOUBLE_EQ(r->curve[0].fraction, 0.5);
  EXPECT_FALSE(r->corners.mean_mm.has_value());  // no corner annotated anywhere
  EXPECT_FALSE(r->corners.stddev_mm.has_value());
}

TEST(EvaluateSequence, EmptyInputsAndPointTableOverload) {
  const auto empty = hotrack::evaluateSequence(std::vector<AnnotatedPoints>(),
                                               std::vector<AnnotatedPoints>(), kBox);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->evaluated_frames, 0);
  EXPECT_FALSE(empty->combined.mean_mm.has_value());
  EXPECT_EQ(empty->curve.front().fraction, 0.0);  // no frames: 0, not NaN

  const SequenceData d = threeFrames();
  hotrack::PointTable est, truth;
  est.rows = d.estimate;
  truth.rows = d.truth;
  const auto r = hotrack::evaluateSequence(est, truth, kBox);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(mm(r->combined.mean_mm), 4.25, kTol);
}

TEST(EvaluateSequence, RejectsBadArguments) {
  SequenceData d = threeFrames();
  hotrack::EvaluationOptions options;
  options.thresholds_mm = {0, 5, 4};
  auto r = hotrack::evaluateSequence(d.estimate, d.truth, kBox, options);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("thresholds_mm[2]"), std::string::npos);
  options.thresholds_mm = {std::numeric_limits<double>::quiet_NaN()};
  r = hotrack::evaluateSequence(d.estimate, d.truth, kBox, options);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("thresholds_mm[0]"), std::string::npos);

  r = hotrack::evaluateSequence(d.estimate, d.truth, shape(ObjectShape::kSphere, -1));
  ASSERT_FALSE(r.ok());

  d.estimate.push_back(row(1));
  r = hotrack::evaluateSequence(d.estimate, d.truth, kBox);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("estimate has two rows for frame 1"), std::string::npos)
      << r.status().message();
  d.estimate.pop_back();
  d.truth.push_back(row(2));
  r = hotrack::evaluateSequence(d.estimate, d.truth, kBox);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("truth has two rows for frame 2"), std::string::npos)
      << r.status().message();
}

}  // namespace

// Analytic Jacobians of the forward kinematics against central finite differences taken with
// HandPose::applyIncrement, and the increment itself.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "hotrack/hand_model.h"
#include "model/hand_test_poses.h"

namespace hotrack {
namespace {

constexpr double kPi = 3.14159265358979323846;

// All 51 points (keypoints, then Gaussian centres) of a pose.
std::array<Eigen::Vector3d, kHandNumPoints> points(const HandModel& model, const HandPose& pose) {
  HandKinematics k;
  EXPECT_TRUE(model.evaluate(pose, &k, false).ok());
  std::array<Eigen::Vector3d, kHandNumPoints> p;
  for (int i = 0; i < kHandNumKeypoints; ++i) p[i] = k.keypoints[i];
  for (int g = 0; g < kHandNumGaussians; ++g) p[kHandNumKeypoints + g] = k.gaussians[g].mean;
  return p;
}

// Every analytic 3×26 Jacobian against central differences (p(δ = +h e_d) − p(δ = −h e_d)) / 2h
// with h = 1e-6, the perturbation applied through applyIncrement, at 50 random poses inside the
// limits per hand side and scale (fixed seed). Tolerance per entry: |a − n| <= 1e-5·max(1, |n|).
// Central differences are exact to O(h²·|p'''|) ≈ 1e-10 here, and rounding adds about
// ε·|p|/h ≈ 2e-16 · 1000 / 1e-6 ≈ 2e-7 mm/unit, well below the tolerance; a wrong sign, axis or
// centre errs by O(|p − c|) ≫ 1e-5.
TEST(HandKinematics, JacobiansMatchCentralDifferences) {
  constexpr double kStep = 1e-6;
  std::mt19937_64 rng(26);
  int checked = 0;
  double worst = 0;
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    for (double scale : {0.8, 1.0, 1.2}) {
      Expected<HandModel> model = HandModel::defaultModel(side, scale);
      ASSERT_TRUE(model.ok());
      HandKinematics k;
      for (int trial = 0; trial < 50; ++trial) {
        const HandPose pose = randomPose(*model, rng);
        ASSERT_TRUE(model->evaluate(pose, &k, true).ok());
        ASSERT_TRUE(k.hasJacobians());
        for (int dof = 0; dof < kHandNumDofs; ++dof) {
          std::array<double, kHandNumDofs> delta{};
          HandPose plus = pose, minus = pose;
          delta[dof] = kStep;
          ASSERT_TRUE(plus.applyIncrement(delta.data()).ok());
          delta[dof] = -kStep;
          ASSERT_TRUE(minus.applyIncrement(delta.data()).ok());
          const auto p_plus = points(*model, plus);
          const auto p_minus = points(*model, minus);
          for (int p = 0; p < kHandNumPoints; ++p) {
            const Eigen::Vector3d numeric = (p_plus[p] - p_minus[p]) / (2 * kStep);
            const Eigen::Vector3d analytic =
                p < kHandNumKeypoints
                    ? Eigen::Vector3d(k.keypointJacobian(p).col(dof))
                    : Eigen::Vector3d(k.gaussianJacobian(p - kHandNumKeypoints).col(dof));
            for (int r = 0; r < 3; ++r) {
              const double error = std::abs(analytic[r] - numeric[r]);
              const double tolerance = 1e-5 * std::max(1.0, std::abs(numeric[r]));
              worst = std::max(worst, error / tolerance);
              ASSERT_LE(error, tolerance)
                  << handSideName(side) << " scale " << scale << " trial " << trial << " point "
                  << p << " dof " << handDofName(dof) << " row " << r << ": analytic "
                  << analytic[r] << " numeric " << numeric[r];
              ++checked;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 3 * 50 * kHandNumDofs * kHandNumPoints * 3);
  RecordProperty("worst_error_over_tolerance", std::to_string(worst));
}

// Columns are exact zeros for joints off a point's chain (the optimiser may rely on sparsity).
TEST(HandKinematics, JacobianIsZeroOffTheChain) {
  const HandModel model;
  std::mt19937_64 rng(5);
  HandKinematics k;
  ASSERT_TRUE(model.evaluate(randomPose(model, rng), &k, true).ok());
  for (int g = 0; g < kHandNumGaussians; ++g) {
    const HandPointJacobian jac = k.gaussianJacobian(g);
    EXPECT_EQ(jac.leftCols<3>(), Eigen::Matrix3d::Identity());
    for (int dof = kHandNumGlobalDofs; dof < kHandNumDofs; ++dof) {
      if (!model.gaussian(g).movedBy(dof)) {
        EXPECT_TRUE(jac.col(dof).isZero(0)) << "gaussian " << g << " dof " << handDofName(dof);
      } else {
        EXPECT_GT(jac.col(dof).norm(), 1.0) << "gaussian " << g << " dof " << handDofName(dof);
      }
    }
  }
  // The wrist moves with the translation only; rotation turns about it.
  EXPECT_TRUE(k.keypointJacobian(0).rightCols<kHandNumDofs - 3>().isZero(0));
}

TEST(HandKinematics, EvaluatingWithoutJacobiansGivesTheSamePoints) {
  const HandModel model;
  std::mt19937_64 rng(3);
  const HandPose pose = randomPose(model, rng);
  HandKinematics with, without;
  ASSERT_TRUE(model.evaluate(pose, &with, true).ok());
  ASSERT_TRUE(model.evaluate(pose, &without, false).ok());
  EXPECT_FALSE(without.hasJacobians());
  EXPECT_EQ(without.jacobianData(), nullptr);
  for (int i = 0; i < kHandNumKeypoints; ++i) EXPECT_EQ(with.keypoints[i], without.keypoints[i]);
  for (int g = 0; g < kHandNumGaussians; ++g)
    EXPECT_EQ(with.gaussians[g].mean, without.gaussians[g].mean);
  // The output is reused without reallocation.
  const double* data = with.jacobianData();
  ASSERT_TRUE(model.evaluate(randomPose(model, rng), &with, true).ok());
  EXPECT_EQ(with.jacobianData(), data);
}

TEST(HandKinematics, BoneFramesPlaceTheKeypoints) {
  const HandModel model;
  std::mt19937_64 rng(4);
  HandKinematics k;
  ASSERT_TRUE(model.evaluate(randomPose(model, rng), &k, false).ok());
  // A finger's joints are its bones' origins, the tip is the distal frame's (0, length, 0).
  const auto& distal = k.cam_from_bone[static_cast<int>(HandBone::kRingDistal)];
  EXPECT_LE((distal.translation - k.keypoints[static_cast<int>(HandKeypoint::kRingDip)]).norm(),
            1e-12);
  EXPECT_LE((distal * Eigen::Vector3d(0, model.boneLength(HandBone::kRingDistal), 0) -
             k.fingertip(HandFinger::kRing))
                .norm(),
            1e-9);
  for (const RigidPose& frame : k.cam_from_bone) {
    EXPECT_LE((frame.rotation.transpose() * frame.rotation - Eigen::Matrix3d::Identity()).norm(),
              1e-12);
    EXPECT_NEAR(frame.rotation.determinant(), 1.0, 1e-12);
  }
}

// ---- HandPose ----

TEST(HandPose, IncrementTurnsAboutCameraAxesOnTheLeft) {
  HandPose pose;
  pose.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::array<double, kHandNumDofs> delta{};
  delta[0] = 1;
  delta[2] = -2;
  delta[5] = 0.3;  // about the camera z axis
  delta[6 + 7] = 0.25;
  ASSERT_TRUE(pose.applyIncrement(delta.data()).ok());
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LE((pose.rotation - expected).norm(), 1e-14);
  EXPECT_EQ(pose.translation, Eigen::Vector3d(1, 0, -2));
  EXPECT_EQ(pose.angles[7], 0.25);
  EXPECT_EQ(pose.angles[6], 0.0);
}

TEST(HandPose, TinyIncrementsUseTheSeriesAndStayOnSO3) {
  HandPose pose;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal(0, 1);
  for (int i = 0; i < 10000; ++i) {
    std::array<double, kHandNumDofs> delta{};
    delta[3] = 1e-3 * normal(rng);
    delta[4] = 1e-9 * normal(rng);  // below the series threshold
    delta[5] = 0.5 * normal(rng);
    ASSERT_TRUE(pose.applyIncrement(delta.data()).ok());
  }
  EXPECT_LE((pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity()).norm(),
            1e-14);
  EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-14);
  // One increment below the threshold equals the exact rotation.
  HandPose small;
  std::array<double, kHandNumDofs> delta{};
  delta[4] = 3e-5;
  ASSERT_TRUE(small.applyIncrement(delta.data()).ok());
  const Eigen::Matrix3d exact =
      Eigen::AngleAxisd(3e-5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LE((small.rotation - exact).norm(), 1e-15);
}

TEST(HandPose, IncrementRejectsNullAndNonFiniteAndLeavesThePose) {
  HandPose pose;
  pose.angles[2] = 0.5;
  EXPECT_EQ(pose.applyIncrement(nullptr).code(), StatusCode::kInvalidArgument);
  std::array<double, kHandNumDofs> delta{};
  delta[0] = 5;
  delta[14] = std::nan("");
  const Status s = pose.applyIncrement(delta.data());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("delta[14] (middle_mcp_flexion)"), std::string::npos) << s.message();
  EXPECT_EQ(pose.translation, Eigen::Vector3d::Zero());
  EXPECT_EQ(pose.angles[2], 0.5);
}

TEST(HandPose, VectorRoundTrip) {
  std::mt19937_64 rng(12);
  const HandModel model;
  for (int trial = 0; trial < 100; ++trial) {
    const HandPose pose = randomPose(model, rng);
    const std::array<double, kHandNumDofs> v = pose.toVector();
    const Eigen::Vector3d w(v[3], v[4], v[5]);
    EXPECT_LE(w.norm(), kPi + 1e-12);
    const HandPose back = HandPose::fromVector(v);
    EXPECT_LE((back.rotation - pose.rotation).norm(), 1e-12);
    EXPECT_EQ(back.translation, pose.translation);
    EXPECT_EQ(back.angles, pose.angles);
  }
  // Near a half turn, where axis-angle extraction is delicate.
  HandPose half;
  half.rotation =
      Eigen::AngleAxisd(kPi - 1e-9, Eigen::Vector3d(1, -2, 3).normalized()).toRotationMatrix();
  EXPECT_LE((HandPose::fromVector(half.toVector()).rotation - half.rotation).norm(), 1e-8);
  // The rest pose is the zero vector.
  for (double x : HandPose().toVector()) EXPECT_EQ(x, 0.0);
}

}  // namespace
}  // namespace hotrack

// The hand skeleton and its Gaussians: rest pose worked out by hand, size, joint directions,
// left/right mirror, limits and clamping, the Gaussians' DOF sets (Eq. 11), validation.
#include "hotrack/hand_model.h"
#include "model/hand_test_poses.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace hotrack {
namespace {

constexpr double kPi = 3.14159265358979323846;

HandModel makeModel(HandSide side, double scale) {
  Expected<HandModel> model = HandModel::defaultModel(side, scale);
  EXPECT_TRUE(model.ok()) << model.status().toString();
  return model.ok() ? *model : HandModel();
}

HandKinematics evaluate(const HandModel& model, const HandPose& pose) {
  HandKinematics out;
  const Status status = model.evaluate(pose, &out, false);
  EXPECT_TRUE(status.ok()) << status.toString();
  return out;
}

void expectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol,
                const std::string& what) {
  EXPECT_LE((actual - expected).norm(), tol)
      << what << ": got " << actual.transpose() << ", expected " << expected.transpose();
}

// ---- Rest pose by hand ----
//
// Default right hand, scale 1, identity pose (hand-local = camera frame). From hand_defaults.cc:
//   wrist = (0, 0, 0).
//   Fingers at rest are straight along +y from their MCP, so MCP = origin, PIP = MCP + (0, L1),
//   DIP = PIP + (0, L2), tip = DIP + (0, L3), z = 0:
//     index  MCP (23, 80)  L = 46, 27, 20  → PIP (23, 126), DIP (23, 153), tip (23, 173)
//     middle MCP (0, 84)   L = 50, 30, 21  → PIP (0, 134),  DIP (0, 164),  tip (0, 185)
//     ring   MCP (−20, 80) L = 47, 29, 21  → PIP (−20, 127), DIP (−20, 156), tip (−20, 177)
//     little MCP (−38, 72) L = 37, 22, 19  → PIP (−38, 109), DIP (−38, 131), tip (−38, 150)
//   Thumb: CMC (20, 24, 6), straight along d = (sin 45°, cos 45°, 0) = (0.70710678, 0.70710678,
//   0) (its 60° pronation turns it about d, which moves no point on its axis), L = 44, 33, 27:
//     MCP = CMC + 44 d = (20 + 31.11269837, 24 + 31.11269837, 6)
//     IP  = CMC + 77 d = (20 + 54.44722215, 24 + 54.44722215, 6)
//     tip = CMC + 104 d = (20 + 73.53910524, 24 + 73.53910524, 6)
const std::array<Eigen::Vector3d, kHandNumKeypoints>& restKeypointsByHand() {
  static const std::array<Eigen::Vector3d, kHandNumKeypoints> points = {
      Eigen::Vector3d(0, 0, 0),
      Eigen::Vector3d(20, 24, 6),
      Eigen::Vector3d(51.11269837, 55.11269837, 6),
      Eigen::Vector3d(74.44722215, 78.44722215, 6),
      Eigen::Vector3d(93.53910524, 97.53910524, 6),
      Eigen::Vector3d(23, 80, 0),
      Eigen::Vector3d(23, 126, 0),
      Eigen::Vector3d(23, 153, 0),
      Eigen::Vector3d(23, 173, 0),
      Eigen::Vector3d(0, 84, 0),
      Eigen::Vector3d(0, 134, 0),
      Eigen::Vector3d(0, 164, 0),
      Eigen::Vector3d(0, 185, 0),
      Eigen::Vector3d(-20, 80, 0),
      Eigen::Vector3d(-20, 127, 0),
      Eigen::Vector3d(-20, 156, 0),
      Eigen::Vector3d(-20, 177, 0),
      Eigen::Vector3d(-38, 72, 0),
      Eigen::Vector3d(-38, 109, 0),
      Eigen::Vector3d(-38, 131, 0),
      Eigen::Vector3d(-38, 150, 0),
  };
  return points;
}

TEST(HandModel, RestPoseKeypointsMatchTheHandComputation) {
  for (double scale : {1.0, 0.8, 1.2}) {
    const HandModel model = makeModel(HandSide::kRight, scale);
    const HandKinematics k = evaluate(model, HandPose());
    for (int i = 0; i < kHandNumKeypoints; ++i) {
      // 1e-7 mm: the hand values above are rounded to 8 decimals.
      expectNear(k.keypoints[i], scale * restKeypointsByHand()[i], 1e-7,
                 "keypoint " + std::to_string(i) + " at scale " + std::to_string(scale));
    }
  }
}

TEST(HandModel, RestPoseUnderAGlobalPoseIsRotatedAndTranslated) {
  const HandModel model = makeModel(HandSide::kRight, 1.0);
  HandPose pose;
  pose.translation = Eigen::Vector3d(10, -20, 400);
  pose.rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const HandKinematics k = evaluate(model, pose);
  for (int i = 0; i < kHandNumKeypoints; ++i) {
    expectNear(k.keypoints[i], pose.rotation * restKeypointsByHand()[i] + pose.translation, 1e-7,
               "keypoint " + std::to_string(i));
  }
  expectNear(k.fingertip(HandFinger::kMiddle),
             pose.rotation * Eigen::Vector3d(0, 185, 0) + pose.translation, 1e-9, "middle tip");
}

TEST(HandModel, WristToMiddleTipIs185mmTimesScale) {
  for (double scale : {0.8, 1.0, 1.2}) {
    const HandModel model = makeModel(HandSide::kLeft, scale);
    const HandKinematics k = evaluate(model, HandPose());
    const double length = (k.fingertip(HandFinger::kMiddle) - k.keypoints[0]).norm();
    EXPECT_NEAR(length, 185.0 * scale, 1e-9) << "scale " << scale;
  }
}

// Index MCP flexed by 90°: the finger turns about +x from +y to +z (toward the palm side), so
// PIP = MCP + 46·(0, 0, 1) = (23, 80, 46) and the straight rest of the finger continues along
// +z: tip = (23, 80, 46 + 27 + 20) = (23, 80, 93).
TEST(HandModel, FlexionCurlsTowardThePalmNormal) {
  const HandModel model = makeModel(HandSide::kRight, 1.0);
  HandPose pose;
  pose.angles[angleIndex(HandDof::kIndexMcpFlexion)] = kPi / 2;
  const HandKinematics k = evaluate(model, pose);
  expectNear(k.keypoints[static_cast<int>(HandKeypoint::kIndexPip)], Eigen::Vector3d(23, 80, 46),
             1e-9, "index PIP");
  expectNear(k.fingertip(HandFinger::kIndex), Eigen::Vector3d(23, 80, 93), 1e-9, "index tip");
  // The middle finger did not move.
  expectNear(k.fingertip(HandFinger::kMiddle), Eigen::Vector3d(0, 185, 0), 1e-9, "middle tip");
}

// Index MCP abducted by θ = 0.25: positive turns toward the thumb (+x on a right hand):
// PIP = (23 + 46 sin θ, 80 + 46 cos θ, 0); on the mirrored left hand x changes sign.
TEST(HandModel, PositiveAbductionTurnsTowardTheThumb) {
  const double theta = 0.25;
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    const double sx = side == HandSide::kRight ? 1 : -1;
    const HandModel model = makeModel(side, 1.0);
    HandPose pose;
    pose.angles[angleIndex(HandDof::kIndexMcpAbduction)] = theta;
    const HandKinematics k = evaluate(model, pose);
    expectNear(k.keypoints[static_cast<int>(HandKeypoint::kIndexPip)],
               Eigen::Vector3d(sx * (23 + 46 * std::sin(theta)), 80 + 46 * std::cos(theta), 0),
               1e-9, std::string("index PIP, ") + handSideName(side));
    // The thumb lies on the same side as the abduction.
    EXPECT_GT(sx * k.fingertip(HandFinger::kThumb).x(), 50);
  }
}

// Thumb CMC flexion by 90° turns the straight thumb from d = (0.70710678, 0.70710678, 0) to
// its rest frame's +z: Rz(−45°)·Ry(−60°)·e_z = Rz(−45°)·(−sin 60°, 0, cos 60°)
// = (−sin 60° cos 45°, sin 60° sin 45°, 0.5) = (−0.6123724357, 0.6123724357, 0.5).
// tip = CMC + 104·that = (20 − 63.68673331, 24 + 63.68673331, 6 + 52).
TEST(HandModel, ThumbFlexionCurlsAcrossThePalm) {
  const HandModel model = makeModel(HandSide::kRight, 1.0);
  HandPose pose;
  pose.angles[angleIndex(HandDof::kThumbCmcFlexion)] = kPi / 2;
  const HandKinematics k = evaluate(model, pose);
  expectNear(k.fingertip(HandFinger::kThumb), Eigen::Vector3d(-43.68673331, 87.68673331, 58), 1e-7,
             "thumb tip");
}

// ---- Left is the mirror of right ----

TEST(HandModel, LeftHandIsTheExactMirrorOfTheRightHand) {
  std::mt19937_64 rng(20160817);
  const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (double scale : {0.8, 1.0, 1.2}) {
    const HandModel right = makeModel(HandSide::kRight, scale);
    const HandModel left = makeModel(HandSide::kLeft, scale);
    for (int trial = 0; trial < 50; ++trial) {
      const HandPose pose = randomPose(right, rng);
      const HandKinematics kr = evaluate(right, pose);
      const HandKinematics kl = evaluate(left, pose);
      // p_left = t + R·M·Rᵀ·(p_right − t): mirror in the hand-local frame.
      const Eigen::Matrix3d cam_mirror = pose.rotation * mirror * pose.rotation.transpose();
      for (int i = 0; i < kHandNumKeypoints; ++i) {
        expectNear(kl.keypoints[i],
                   pose.translation + cam_mirror * (kr.keypoints[i] - pose.translation), 1e-9,
                   "keypoint " + std::to_string(i));
      }
      for (int g = 0; g < kHandNumGaussians; ++g) {
        expectNear(kl.gaussians[g].mean,
                   pose.translation + cam_mirror * (kr.gaussians[g].mean - pose.translation), 1e-9,
                   "gaussian " + std::to_string(g));
        EXPECT_EQ(kl.gaussians[g].sigma, kr.gaussians[g].sigma);
      }
    }
  }
}

TEST(HandModel, LeftAndRightDifferAwayFromTheMirrorPlane) {
  // Guards the test above against a mirror that does nothing: the thumbs lie on opposite sides.
  const HandKinematics kr = evaluate(makeModel(HandSide::kRight, 1.0), HandPose());
  const HandKinematics kl = evaluate(makeModel(HandSide::kLeft, 1.0), HandPose());
  EXPECT_NEAR(kr.fingertip(HandFinger::kThumb).x(), 93.53910524, 1e-7);
  EXPECT_NEAR(kl.fingertip(HandFinger::kThumb).x(), -93.53910524, 1e-7);
}

// ---- Limits and clamping ----

TEST(HandModel, DefaultLimitsContainTheRestPoseAndAreOrdered) {
  const auto limits = defaultHandAngleLimits();
  for (int i = 0; i < kHandNumAngles; ++i) {
    EXPECT_LT(limits[i].lower, limits[i].upper) << handDofName(6 + i);
    EXPECT_LE(limits[i].lower, 0) << handDofName(6 + i);
    EXPECT_GE(limits[i].upper, 0) << handDofName(6 + i);
  }
  // Spot values from the cited sources (Lin, Wu & Huang 2000: PIP 0–110°, MCP abduction ±15°).
  EXPECT_NEAR(limits[angleIndex(HandDof::kMiddlePipFlexion)].upper, 110 * kPi / 180, 1e-12);
  EXPECT_NEAR(limits[angleIndex(HandDof::kRingMcpAbduction)].lower, -15 * kPi / 180, 1e-12);
}

TEST(HandModel, ClampPutsEveryAngleIntoItsLimitsAndKeepsTheRest) {
  const HandModel model = makeModel(HandSide::kRight, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-4, 4);
  int clamped_count = 0;
  for (int trial = 0; trial < 100; ++trial) {
    HandPose pose = randomPose(model, rng);
    for (double& a : pose.angles) a = wide(rng);
    const HandPose c = model.clamped(pose);
    EXPECT_TRUE(model.withinLimits(c));
    EXPECT_EQ(c.translation, pose.translation);
    EXPECT_EQ(c.rotation, pose.rotation);
    for (int i = 0; i < kHandNumAngles; ++i) {
      const HandAngleLimit& l = model.limit(i);
      if (pose.angles[i] < l.lower) {
        EXPECT_EQ(c.angles[i], l.lower);
        ++clamped_count;
      } else if (pose.angles[i] > l.upper) {
        EXPECT_EQ(c.angles[i], l.upper);
        ++clamped_count;
      } else {
        EXPECT_EQ(c.angles[i], pose.angles[i]);
      }
    }
  }
  EXPECT_GT(clamped_count, 500);  // the draw really went outside the limits
  HandPose outside;
  outside.angles[angleIndex(HandDof::kIndexPipFlexion)] = -0.1;
  EXPECT_FALSE(model.withinLimits(outside));
  EXPECT_TRUE(model.withinLimits(HandPose()));
}

// ---- Gaussians ----

TEST(HandModel, ThirtyGaussiansWithPartsAndOneFingertipPerFinger) {
  const HandModel model = makeModel(HandSide::kRight, 1.2);
  std::array<int, kNumPartLabels> per_part{};
  int tips = 0;
  for (int g = 0; g < kHandNumGaussians; ++g) {
    const HandGaussianInfo& info = model.gaussian(g);
    ++per_part[static_cast<int>(info.part)];
    tips += info.fingertip ? 1 : 0;
    EXPECT_DOUBLE_EQ(info.sigma_mm, 1.2 * model.spec().gaussians[g].sigma_mm);
  }
  EXPECT_EQ(per_part[static_cast<int>(PartLabel::kPalm)], 9);
  EXPECT_EQ(per_part[static_cast<int>(PartLabel::kThumb)], 5);
  for (PartLabel l : {PartLabel::kIndex, PartLabel::kMiddle, PartLabel::kRing, PartLabel::kLittle})
    EXPECT_EQ(per_part[static_cast<int>(l)], 4) << partLabelName(l);
  EXPECT_EQ(tips, 5);
  for (int f = 0; f < kHandNumFingers; ++f) {
    const HandFinger finger = static_cast<HandFinger>(f);
    const HandGaussianInfo& tip = model.gaussian(model.fingertipGaussian(finger));
    EXPECT_TRUE(tip.fingertip);
    EXPECT_EQ(tip.bone, static_cast<HandBone>(3 + 3 * f)) << handFingerName(finger);
    EXPECT_EQ(tip.part, handFingerPart(finger));
  }
}

TEST(HandModel, FingertipGaussianEndsAtTheFingertip) {
  // The distal Gaussian sits one sigma short of the tip (§5: sigma ≈ distance to the surface).
  const HandModel model = makeModel(HandSide::kRight, 1.0);
  const HandKinematics k = evaluate(model, HandPose());
  for (int f = 0; f < kHandNumFingers; ++f) {
    const HandFinger finger = static_cast<HandFinger>(f);
    const int g = model.fingertipGaussian(finger);
    EXPECT_NEAR((k.fingertip(finger) - k.gaussians[g].mean).norm(), k.gaussians[g].sigma, 1e-9)
        << handFingerName(finger);
  }
}

TEST(HandModel, DofMaskListsTheJointAnglesOnTheChain) {
  const HandModel model = makeModel(HandSide::kRight, 1.0);
  const auto bits = [](std::initializer_list<HandDof> dofs) {
    std::uint32_t mask = 0;
    for (HandDof d : dofs) mask |= 1u << dofIndex(d);
    return mask;
  };
  EXPECT_EQ(model.gaussian(0).dof_mask, 0u);  // palm
  EXPECT_EQ(model.gaussian(model.fingertipGaussian(HandFinger::kIndex)).dof_mask,
            bits({HandDof::kIndexMcpFlexion, HandDof::kIndexMcpAbduction, HandDof::kIndexPipFlexion,
                  HandDof::kIndexDipFlexion}));
  EXPECT_EQ(model.gaussian(9).dof_mask,  // first thumb Gaussian, on the metacarpal
            bits({HandDof::kThumbCmcFlexion, HandDof::kThumbCmcAbduction}));
  for (int g = 0; g < kHandNumGaussians; ++g)
    EXPECT_EQ(model.gaussian(g).dof_mask & 0x3Fu, 0u) << "global DOFs are never in H_i (Eq. 11)";
}

// The mask must agree with what really moves the Gaussian: turning a joint outside it leaves
// the centre exactly where it was, turning one inside it moves it.
TEST(HandModel, DofMaskAgreesWithTheKinematics) {
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    const HandModel model = makeModel(side, 1.0);
    std::mt19937_64 rng(11);
    const HandPose pose = randomPose(model, rng);
    const HandKinematics base = evaluate(model, pose);
    for (int dof = kHandNumGlobalDofs; dof < kHandNumDofs; ++dof) {
      HandPose moved = pose;
      moved.angles[dof - kHandNumGlobalDofs] += 0.3;
      const HandKinematics k = evaluate(model, moved);
      for (int g = 0; g < kHandNumGaussians; ++g) {
        const double shift = (k.gaussians[g].mean - base.gaussians[g].mean).norm();
        if (model.gaussian(g).movedBy(dof)) {
          EXPECT_GT(shift, 0.1) << "gaussian " << g << " dof " << handDofName(dof);
        } else {
          EXPECT_EQ(shift, 0.0) << "gaussian " << g << " dof " << handDofName(dof);
        }
      }
    }
  }
}

// ---- Errors ----

TEST(HandModel, EvaluateRejectsBadInputAndLeavesTheOutputAlone) {
  const HandModel model;
  HandKinematics out;
  ASSERT_TRUE(model.evaluate(HandPose(), &out, false).ok());
  const Eigen::Vector3d tip = out.fingertip(HandFinger::kIndex);

  EXPECT_EQ(model.evaluate(HandPose(), nullptr, true).code(), StatusCode::kInvalidArgument);

  HandPose nan_angle;
  nan_angle.angles[3] = std::nan("");
  Status s = model.evaluate(nan_angle, &out, true);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("angles[3] (thumb_ip_flexion)"), std::string::npos) << s.message();

  HandPose sheared;
  sheared.rotation(0, 1) = 0.5;
  s = model.evaluate(sheared, &out, true);
  EXPECT_NE(s.message().find("not a rotation"), std::string::npos) << s.message();

  HandPose reflected;
  reflected.rotation(0, 0) = -1;
  EXPECT_FALSE(model.evaluate(reflected, &out, true).ok());

  HandPose far;
  far.translation.y() = INFINITY;
  s = model.evaluate(far, &out, true);
  EXPECT_NE(s.message().find("translation[1]"), std::string::npos) << s.message();

  EXPECT_EQ(out.fingertip(HandFinger::kIndex), tip);
  EXPECT_FALSE(out.hasJacobians());
}

TEST(HandModel, DefaultModelRejectsAScaleOutOfRange) {
  for (double scale : {0.0, -1.0, 0.29, 3.5, std::nan("")}) {
    Expected<HandModel> model = HandModel::defaultModel(HandSide::kRight, scale);
    ASSERT_FALSE(model.ok()) << scale;
    EXPECT_NE(model.status().message().find("scale"), std::string::npos);
  }
}

TEST(HandModel, DefaultConstructedIsTheDefaultRightHand) {
  const HandModel model;
  EXPECT_EQ(model.side(), HandSide::kRight);
  EXPECT_EQ(model.scale(), 1.0);
  EXPECT_TRUE(model.spec() == HandModelSpec::defaults());
  EXPECT_DOUBLE_EQ(model.boneLength(HandBone::kMiddleDistal), 21.0);
}

TEST(HandModel, BonesMayBeGivenInAnyOrder) {
  HandModelSpec spec = HandModelSpec::defaults(HandSide::kLeft, 1.1);
  std::swap(spec.bones[0], spec.bones[15]);
  std::swap(spec.bones[3], spec.bones[7]);
  Expected<HandModel> model = HandModel::create(spec);
  ASSERT_TRUE(model.ok()) << model.status().toString();
  EXPECT_TRUE(model->spec() == HandModelSpec::defaults(HandSide::kLeft, 1.1));
}

// In-memory errors the file tests cannot reach easily; each message names the key.
TEST(HandModelSpec, ValidateNamesTheKey) {
  struct Case {
    const char* what;
    void (*breakIt)(HandModelSpec*);
    const char* expected;
  };
  const Case cases[] = {
      {"duplicate bone", [](HandModelSpec* s) { s->bones[5].name = "index_proximal"; },
       "bones[5].name: bone 'index_proximal' appears twice (also bones[4])"},
      {"too few bones", [](HandModelSpec* s) { s->bones.pop_back(); }, "bones: 15 bones"},
      {"palm with a parent", [](HandModelSpec* s) { s->bones[0].parent = "index_distal"; },
       "bones[0].parent"},
      {"rest rotation on a phalanx",
       [](HandModelSpec* s) { s->bones[2].rest_rotation = Eigen::Vector3d(0, 0.1, 0); },
       "bones[2].rest_rotation: must be zero"},
      {"origin on the palm", [](HandModelSpec* s) { s->bones[0].origin_mm.x() = 1; },
       "bones[0].origin_mm: must be zero"},
      {"nan limit",
       [](HandModelSpec* s) { s->limits[angleIndex(HandDof::kLittleDipFlexion)].upper = NAN; },
       "limits.little_dip_flexion"},
      {"limit beyond pi", [](HandModelSpec* s) { s->limits[0].upper = 4; },
       "limits.thumb_cmc_flexion"},
      {"31 gaussians", [](HandModelSpec* s) { s->gaussians.push_back(s->gaussians[0]); },
       "gaussians: 31 Gaussians, expected 30"},
      {"two fingertips on a finger",
       [](HandModelSpec* s) {
         HandGaussianSpec& g = s->gaussians[28];  // the little middle Gaussian
         g.bone = "little_distal";
         g.fingertip = true;
       },
       "gaussians[29].fingertip: a second fingertip on the little (also gaussians[28])"},
      {"no thumb fingertip", [](HandModelSpec* s) { s->gaussians[13].fingertip = false; },
       "gaussians: no fingertip Gaussian on the thumb"},
      {"fingertip on a proximal bone", [](HandModelSpec* s) { s->gaussians[11].fingertip = true; },
       "gaussians[11].fingertip: only a Gaussian on a distal bone"},
      {"fingertip not distal-most",
       [](HandModelSpec* s) {
         HandGaussianSpec& tip = s->gaussians[29];  // little fingertip
         HandGaussianSpec extra = tip;
         extra.fingertip = false;
         extra.offset_mm.y() += 1;
         s->gaussians[28] = extra;  // replace the little middle Gaussian
       },
       "gaussians[29].fingertip: gaussians[28] lies farther out"},
      {"background part", [](HandModelSpec* s) { s->gaussians[0].part = PartLabel::kBackground; },
       "gaussians[0].part: 'background' is not a hand part"},
      {"infinite offset", [](HandModelSpec* s) { s->gaussians[4].offset_mm.z() = INFINITY; },
       "gaussians[4].offset_mm"},
      // Finite but out of range: these built a model whose energies were NaN at track().
      {"bone too long", [](HandModelSpec* s) { s->bones[6].length_mm = 501; },
       "bones[6].length_mm = 501 ('index_distal'): must be a length in [1, 500] mm"},
      {"sigma too large", [](HandModelSpec* s) { s->gaussians[3].sigma_mm = 1e300; },
       "gaussians[3].sigma_mm = 1e+300: must be a length in [0.1, 200] mm"},
      {"offset too far", [](HandModelSpec* s) { s->gaussians[4].offset_mm.x() = -600; },
       "gaussians[4].offset_mm: each coordinate must be within ±500 mm"},
      {"rest rotation of many turns",
       [](HandModelSpec* s) { s->bones[1].rest_rotation = Eigen::Vector3d(100, 0, 0); },
       "bones[1].rest_rotation: angle 100 rad: must be at most 2 pi"},
  };
  for (const Case& c : cases) {
    HandModelSpec spec = HandModelSpec::defaults();
    ASSERT_TRUE(spec.validate().ok());
    c.breakIt(&spec);
    const Status s = spec.validate();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << c.what;
    EXPECT_NE(s.message().find(c.expected), std::string::npos)
        << c.what << ": '" << s.message() << "' does not contain '" << c.expected << "'";
    EXPECT_FALSE(HandModel::create(spec).ok()) << c.what;
  }
}

TEST(HandModel, NamesOfDofsBonesAndFingers) {
  EXPECT_STREQ(handDofName(0), "translation_x");
  EXPECT_STREQ(handDofName(dofIndex(HandDof::kThumbCmcAbduction)), "thumb_cmc_abduction");
  EXPECT_STREQ(handDofName(dofIndex(HandDof::kLittleDipFlexion)), "little_dip_flexion");
  EXPECT_STREQ(handDofName(26), "unknown");
  EXPECT_STREQ(handBoneName(HandBone::kRingMiddle), "ring_middle");
  EXPECT_STREQ(handFingerName(HandFinger::kLittle), "little");
  EXPECT_EQ(fingertipKeypoint(HandFinger::kRing), static_cast<int>(HandKeypoint::kRingTip));
  EXPECT_EQ(dofIndex(HandDof::kRingMcpFlexion), 18);
  EXPECT_EQ(angleIndex(HandDof::kThumbCmcFlexion), 0);
}

}  // namespace
}  // namespace hotrack

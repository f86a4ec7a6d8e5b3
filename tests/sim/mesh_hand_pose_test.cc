// Retargeting our poses onto the WebXR hand mesh: the rig's sides and palm-side axes, joints on
// our joints at random poses within the limits, the fingertips' surface at our fingertips, the
// fingers' surface around our bones, and flexion bending the mesh toward the palm.
#include "sim/mesh_hand_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

#include "hotrack/hand_model.h"

namespace hotrack {
namespace {

using internal::MeshHandData;
using internal::MeshHandRig;
using internal::MeshSkinTransforms;

struct Mesh {
  MeshHandData data;
  MeshHandRig rig;
};

Mesh loadMesh(HandSide side) {
  const std::string path = std::string(HOTRACK_TEST_SOURCE_DIR) +
                           "/models/meshes/webxr-generic-hand/" +
                           (side == HandSide::kLeft ? "left.glb" : "right.glb");
  Expected<MeshHandData> data = internal::loadMeshHand(path);
  EXPECT_TRUE(data.ok()) << data.status().toString();
  Mesh mesh;
  if (!data.ok()) return mesh;
  mesh.data = *data;
  Expected<MeshHandRig> rig = internal::buildMeshHandRig(mesh.data);
  EXPECT_TRUE(rig.ok()) << rig.status().toString();
  if (rig.ok()) mesh.rig = *rig;
  return mesh;
}

HandPose randomPose(const HandModel& model, std::mt19937* rng) {
  HandPose pose;
  std::normal_distribution<double> normal;
  const Eigen::Quaterniond q(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  pose.rotation = q.normalized().toRotationMatrix();
  pose.translation = Eigen::Vector3d(20, -10, 500);
  for (int i = 0; i < kHandNumAngles; ++i) {
    std::uniform_real_distribution<double> angle(model.limit(i).lower, model.limit(i).upper);
    pose.angles[i] = angle(*rng);
  }
  return pose;
}

double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - s * ab).norm();
}

// The distance from p to the triangle (a, b, c): Ericson, Real-Time Collision Detection, 5.1.5.
double triangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// The joint carrying most of a vertex's weight.
int dominantJoint(const MeshHandData& mesh, std::size_t v) {
  int best = 0;
  for (int c = 1; c < 4; ++c) {
    if (mesh.weights[v][c] > mesh.weights[v][best]) best = c;
  }
  return mesh.joints[v][best];
}

Eigen::Vector3d apply(const internal::SkinTransform& t, const Eigen::Vector3d& p) {
  return t.linear * p + t.offset;
}

TEST(MeshHandRig, SidesAndPalmSide) {
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    SCOPED_TRACE(handSideName(side));
    const Mesh mesh = loadMesh(side);
    EXPECT_EQ(mesh.rig.side, side);
    // The rig's +z (from WebXR's −y) must be the palm side. The bind pose shows it: the palm's
    // transverse arch puts the index, ring and little knuckles on the palm side of the middle
    // one (measured 4.8, 4.2, 11.7 mm), and the opposed thumb's tip lies well in front of the
    // palm (46 mm).
    const Eigen::Vector3d z = mesh.rig.canonical[internal::kMeshWrist].col(2);
    const Eigen::Vector3d& middle = mesh.rig.origin[internal::firstMeshJoint(2) + 1];
    for (int f : {1, 3, 4}) {
      const Eigen::Vector3d& mcp = mesh.rig.origin[internal::firstMeshJoint(f) + 1];
      EXPECT_GT((mcp - middle).dot(z), 2.0) << "finger " << f;
    }
    EXPECT_GT((mesh.rig.origin[4] - mesh.rig.origin[internal::kMeshWrist]).dot(z), 30.0);
  }
}

TEST(MeshHandRig, MirroredRightIsLeft) {
  const Mesh right = loadMesh(HandSide::kRight);
  const Mesh left = loadMesh(HandSide::kLeft);
  Mesh mirrored = right;
  internal::mirrorMeshHand(&mirrored.data);
  Expected<MeshHandRig> rig = internal::buildMeshHandRig(mirrored.data);
  ASSERT_TRUE(rig.ok()) << rig.status().toString();
  EXPECT_EQ(rig->side, HandSide::kLeft);
  // The joints in the wrist's canonical frame: the shipped left hand is the right one's mirror.
  auto local = [](const MeshHandRig& r, int j) -> Eigen::Vector3d {
    return r.canonical[internal::kMeshWrist].transpose() * (r.origin[j] - r.origin[0]);
  };
  double worst = 0;
  int close = 0;
  for (int j = 0; j < internal::kMeshHandNumJoints; ++j) {
    const double d = (local(*rig, j) - local(left.rig, j)).norm();
    worst = std::max(worst, d);
    close += d < 0.5;
  }
  // Measured: 23 joints within 0.1 mm; the shipped left hand's index metacarpal and proximal
  // joints sit 7.4 and 3.5 mm from the mirror's (the pair is not an exact reflection).
  std::printf(
      "[ measured ] mirrored right.glb against left.glb: %d joints within 0.5 mm, "
      "worst %.2f mm\n",
      close, worst);
  EXPECT_GE(close, 23);
  EXPECT_LT(worst, 10.0);
}

TEST(MeshHandPose, JointsOnOurJointsAtRandomPoses) {
  std::mt19937 rng(7);
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    SCOPED_TRACE(handSideName(side));
    const Mesh mesh = loadMesh(side);
    // A smaller hand than the default, as a perturbed training hand would be.
    Expected<HandModel> model = HandModel::defaultModel(side, side == HandSide::kLeft ? 0.9 : 1.0);
    ASSERT_TRUE(model.ok());
    HandKinematics kin;
    MeshSkinTransforms t;
    double worst_joint = 0, worst_end = 0, worst_tip = 0;
    for (int trial = 0; trial < 20; ++trial) {
      ASSERT_TRUE(model->evaluate(randomPose(*model, &rng), &kin, false).ok());
      internal::retargetMeshHand(mesh.rig, kin, &t);
      // Each phalanx's transform puts its own joint and the next on ours.
      for (int f = 0; f < kHandNumFingers; ++f) {
        const int first_bone = internal::firstMeshJoint(f) + (f == 0 ? 0 : 1);
        for (int k = 0; k < 3; ++k) {
          const int j = first_bone + k;
          worst_joint = std::max(
              worst_joint, (apply(t[j], mesh.rig.origin[j]) - kin.keypoints[1 + 4 * f + k]).norm());
          if (k < 2)
            worst_end = std::max(
                worst_end,
                (apply(t[j], mesh.rig.origin[j + 1]) - kin.keypoints[2 + 4 * f + k]).norm());
        }
        // The end of the mesh's distal phalanx (its fingertip's skin) on our fingertip.
        const int distal = first_bone + 2;
        const Eigen::Vector3d end =
            mesh.rig.origin[distal] + mesh.rig.length[distal] * mesh.rig.canonical[distal].col(1);
        worst_tip = std::max(worst_tip, (apply(t[distal], end) - kin.keypoints[4 + 4 * f]).norm());
      }
      worst_joint =
          std::max(worst_joint, (apply(t[0], mesh.rig.origin[0]) - kin.keypoints[0]).norm());
      // The metacarpals end on our MCPs.
      for (int f = 1; f < kHandNumFingers; ++f) {
        const int first = internal::firstMeshJoint(f);
        worst_end = std::max(
            worst_end,
            (apply(t[first], mesh.rig.origin[first + 1]) - kin.keypoints[1 + 4 * f]).norm());
      }
    }
    {
      // Not a bound, a fact to know: where the palm (the mesh's wrist joint) carries the mesh's
      // thumb base and knuckles, against our CMC and MCPs. The thumb metacarpal and the finger
      // metacarpals span the difference, so the skin between them stretches by that much.
      HandPose rest;
      rest.translation = Eigen::Vector3d(0, 0, 500);
      ASSERT_TRUE(model->evaluate(rest, &kin, false).ok());
      internal::retargetMeshHand(mesh.rig, kin, &t);
      std::printf(
          "[ measured ] %s at rest: the palm carries the mesh's thumb base %.1f mm from "
          "our CMC, its knuckles",
          handSideName(side), (apply(t[0], mesh.rig.origin[1]) - kin.keypoints[1]).norm());
      for (int f = 1; f < kHandNumFingers; ++f) {
        const int mcp = internal::firstMeshJoint(f) + 1;
        std::printf(" %.1f", (apply(t[0], mesh.rig.origin[mcp]) - kin.keypoints[1 + 4 * f]).norm());
      }
      std::printf(" mm from our MCPs\n");
    }
    std::printf("[ measured ] %s: joints %.2g mm, bone ends %.2g mm, tips %.2g mm from ours\n",
                handSideName(side), worst_joint, worst_end, worst_tip);
    EXPECT_LT(worst_joint, 0.01);
    EXPECT_LT(worst_end, 0.01);
    EXPECT_LT(worst_tip, 0.01);
  }
}

TEST(MeshHandPose, SurfaceAroundOurBonesAndTips) {
  std::mt19937 rng(11);
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    SCOPED_TRACE(handSideName(side));
    const Mesh mesh = loadMesh(side);
    const HandModel model = *HandModel::defaultModel(side);
    HandKinematics kin;
    MeshSkinTransforms t;
    std::vector<Eigen::Vector3d> positions, normals;
    double worst_tip = 0, worst_ratio_low = 1e9, worst_ratio_high = 0;
    for (int trial = 0; trial < 10; ++trial) {
      ASSERT_TRUE(model.evaluate(randomPose(model, &rng), &kin, false).ok());
      internal::retargetMeshHand(mesh.rig, kin, &t);
      internal::skinMeshHand(mesh.data, t, &positions, &normals);
      for (int f = 0; f < kHandNumFingers; ++f) {
        // The fingertip keypoint (on our surface) has the mesh's surface next to it.
        double nearest = 1e9;
        for (const auto& tri : mesh.data.triangles)
          nearest = std::min(nearest, triangleDistance(kin.keypoints[4 + 4 * f], positions[tri[0]],
                                                       positions[tri[1]], positions[tri[2]]));
        worst_tip = std::max(worst_tip, nearest);
        // A phalanx's vertices lie about one half width from our bone's axis.
        const int first_bone = internal::firstMeshJoint(f) + (f == 0 ? 0 : 1);
        for (int k = 0; k < 3; ++k) {
          double sum = 0;
          int count = 0;
          for (std::size_t v = 0; v < positions.size(); ++v) {
            if (dominantJoint(mesh.data, v) != first_bone + k) continue;
            sum += segmentDistance(positions[v], kin.keypoints[1 + 4 * f + k],
                                   kin.keypoints[2 + 4 * f + k]);
            ++count;
          }
          ASSERT_GT(count, 5) << "finger " << f << " bone " << k;
          const double half_width = 0.5 * model.spec().bones[1 + 3 * f + k].width_mm;
          const double ratio = sum / count / half_width;
          worst_ratio_low = std::min(worst_ratio_low, ratio);
          worst_ratio_high = std::max(worst_ratio_high, ratio);
        }
      }
    }
    std::printf(
        "[ measured ] %s: fingertip keypoint to mesh <= %.2f mm; phalanx vertices at "
        "%.2f to %.2f of our half width from the bone\n",
        handSideName(side), worst_tip, worst_ratio_low, worst_ratio_high);
    EXPECT_LT(worst_tip, 2.0);  // measured 0.78 mm
    // Measured 0.78 to 1.66: the highest is the thumb's metacarpal, which carries the thenar
    // eminence, and the distal phalanges (ours taper to the tip).
    EXPECT_GT(worst_ratio_low, 0.6);
    EXPECT_LT(worst_ratio_high, 1.8);
  }
}

// Hand shape follows the model: a hand model 20 % larger, or with a longer middle finger,
// gives a mesh hand larger by as much, or with a longer middle finger.
TEST(MeshHandPose, ShapeFollowsTheModel) {
  const Mesh mesh = loadMesh(HandSide::kRight);
  HandPose rest;
  rest.translation = Eigen::Vector3d(0, 0, 500);
  auto extent = [&](const HandModel& model, int label) {
    HandKinematics kin;
    EXPECT_TRUE(model.evaluate(rest, &kin, false).ok());
    MeshSkinTransforms t;
    internal::retargetMeshHand(mesh.rig, kin, &t);
    std::vector<Eigen::Vector3d> positions, normals;
    internal::skinMeshHand(mesh.data, t, &positions, &normals);
    // Along the hand's +y (camera y at this pose), over the vertices of the label's triangles.
    double low = 1e9, high = -1e9;
    for (std::size_t k = 0; k < mesh.data.triangles.size(); ++k) {
      if (label >= 0 && mesh.data.triangle_labels[k] != label) continue;
      for (int v : mesh.data.triangles[k]) {
        low = std::min(low, positions[std::size_t(v)].y());
        high = std::max(high, positions[std::size_t(v)].y());
      }
    }
    return high - low;
  };
  const HandModel normal = *HandModel::defaultModel(HandSide::kRight, 1.0);
  const HandModel large = *HandModel::defaultModel(HandSide::kRight, 1.2);
  const double ratio = extent(large, -1) / extent(normal, -1);
  HandModelSpec spec = HandModelSpec::defaults(HandSide::kRight);
  for (HandBoneSpec& bone : spec.bones) {
    if (bone.name.rfind("middle_", 0) == 0) bone.length_mm *= 1.25;
  }
  const HandModel long_middle = *HandModel::create(spec);
  const int middle = static_cast<int>(PartLabel::kMiddle);
  const double middle_ratio = extent(long_middle, middle) / extent(normal, middle);
  std::printf(
      "[ measured ] scale 1.2: mesh 1.2 × %.4f as long; middle bones × 1.25: middle "
      "finger × %.3f\n",
      ratio / 1.2, middle_ratio);
  EXPECT_NEAR(ratio, 1.2, 0.01);
  EXPECT_GT(middle_ratio, 1.15);
  EXPECT_LT(middle_ratio, 1.3);
}

TEST(MeshHandPose, FlexionBendsTowardThePalm) {
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    SCOPED_TRACE(handSideName(side));
    const Mesh mesh = loadMesh(side);
    const HandModel model = *HandModel::defaultModel(side);
    HandPose rest;
    rest.translation = Eigen::Vector3d(0, 0, 500);
    HandKinematics kin;
    MeshSkinTransforms t;
    std::vector<Eigen::Vector3d> straight, bent, normals;
    for (int f = 0; f < kHandNumFingers; ++f) {
      HandPose flexed = rest;
      const int first_angle = f == 0 ? 0 : 4 * f;   // thumb: CMC flex, abd, MCP, IP
      flexed.angles[first_angle + 2] = 0.8;         // MCP (thumb) / PIP
      flexed.angles[first_angle + 3] = 0.6;         // IP (thumb) / DIP
      if (f > 0) flexed.angles[first_angle] = 0.8;  // MCP
      ASSERT_TRUE(model.evaluate(rest, &kin, false).ok());
      const Eigen::Vector3d tip_rest = kin.keypoints[4 + 4 * f];
      const Eigen::Vector3d palm_side = kin.cam_from_bone[1 + 3 * f].rotation.col(2);
      internal::retargetMeshHand(mesh.rig, kin, &t);
      internal::skinMeshHand(mesh.data, t, &straight, &normals);
      ASSERT_TRUE(model.evaluate(flexed, &kin, false).ok());
      const Eigen::Vector3d ours = kin.keypoints[4 + 4 * f] - tip_rest;
      internal::retargetMeshHand(mesh.rig, kin, &t);
      internal::skinMeshHand(mesh.data, t, &bent, &normals);
      // The mean motion of the fingertip's vertices (its distal phalanx and tip joints).
      const int distal = internal::firstMeshJoint(f) + (f == 0 ? 2 : 3);
      Eigen::Vector3d moved = Eigen::Vector3d::Zero();
      int count = 0;
      for (std::size_t v = 0; v < bent.size(); ++v) {
        const int j = dominantJoint(mesh.data, v);
        if (j != distal && j != distal + 1) continue;
        moved += bent[v] - straight[v];
        ++count;
      }
      ASSERT_GT(count, 5);
      moved /= count;
      const double cosine = moved.normalized().dot(ours.normalized());
      std::printf(
          "[ measured ] %s finger %d: tip vertices moved %.1f mm, %.1f mm to the palm "
          "side; cos to our tip's motion %.3f\n",
          handSideName(side), f, moved.norm(), moved.dot(palm_side), cosine);
      EXPECT_GT(moved.dot(palm_side), 10.0) << "finger " << f;
      EXPECT_GT(cosine, 0.95) << "finger " << f;
    }
  }
}

}  // namespace
}  // namespace hotrack

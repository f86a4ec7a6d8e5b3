// The mesh hand posed by our forward kinematics (see mesh_hand_pose.h for the mapping).
#include "sim/mesh_hand_pose.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

namespace hotrack::internal {

namespace {

constexpr int kMeshMiddleProximal = 11;
constexpr int kMeshIndexProximal = 6;
constexpr int kMeshPinkyProximal = 21;

bool isTip(int joint) { return joint == 4 || (joint >= 5 && joint % 5 == 4); }

// The next joint along the bone that starts at `joint` (the wrist's bone: the palm, to the
// middle finger's knuckle, as our palm frame's +y).
int boneEnd(int joint) { return joint == kMeshWrist ? kMeshMiddleProximal : joint + 1; }

int keypoint(HandKeypoint k) { return static_cast<int>(k); }

SkinTransform makeTransform(const Eigen::Matrix3d& cam_from_bone, const Eigen::Vector3d& cam_joint,
                            const Eigen::Vector3d& scale, const Eigen::Matrix3d& canonical,
                            const Eigen::Vector3d& bind_joint) {
  SkinTransform t;
  t.linear = cam_from_bone * scale.asDiagonal() * canonical.transpose();
  t.offset = cam_joint - t.linear * bind_joint;
  t.normal = t.linear.inverse().transpose();
  return t;
}

}  // namespace

Expected<MeshHandRig> buildMeshHandRig(const MeshHandData& mesh) {
  MeshHandRig rig;
  for (int j = 0; j < kMeshHandNumJoints; ++j) rig.origin[j] = mesh.bind_from_joint[j].translation;
  for (int j = 0; j < kMeshHandNumJoints; ++j) {
    if (isTip(j)) continue;
    const Eigen::Vector3d along = rig.origin[boneEnd(j)] - rig.origin[j];
    rig.length[j] = along.norm();
    if (!(rig.length[j] > 1e-3))
      return invalidArgument(std::string("hand mesh: joint ") + meshJointName(j) +
                             " coincides with the next one");
    const Eigen::Vector3d y = along / rig.length[j];
    // WebXR: a joint's −y points perpendicular to the skin, into the palm.
    const Eigen::Vector3d volar = -mesh.bind_from_joint[j].rotation.col(1);
    Eigen::Vector3d z = volar - volar.dot(y) * y;
    if (!(z.norm() > 0.1))
      return invalidArgument(std::string("hand mesh: joint ") + meshJointName(j) +
                             " has no palm side across its bone");
    z.normalize();
    rig.canonical[j].col(0) = y.cross(z);
    rig.canonical[j].col(1) = y;
    rig.canonical[j].col(2) = z;
  }
  // WebXR's tip joints sit a few mm inside the fingertips (6 mm measured), but our tip
  // keypoint is on the surface: a distal phalanx's length runs to the farthest skin along it.
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (std::size_t c = 0; c < 4; ++c) {
      const int j = mesh.joints[v][c];
      if (mesh.weights[v][c] < 0.5 || !(isTip(j) || isTip(j + 1))) continue;
      const int distal = isTip(j) ? j - 1 : j;
      const double along =
          (mesh.positions[v] - rig.origin[distal]).dot(rig.canonical[distal].col(1));
      rig.length[distal] = std::max(rig.length[distal], along);
    }
  }
  for (int j = 0; j < kMeshHandNumJoints; ++j) {
    if (!isTip(j)) continue;
    rig.canonical[j] = rig.canonical[j - 1];
    rig.length[j] = rig.length[j - 1];
  }
  rig.breadth_mm = (rig.origin[kMeshIndexProximal] - rig.origin[kMeshPinkyProximal]).norm();
  // Our frames' x = y × z points toward the thumb on a right hand, away from it on a left one.
  const Eigen::Vector3d x = rig.canonical[kMeshWrist].col(0);
  rig.side = x.dot(rig.origin[kMeshIndexProximal] - rig.origin[kMeshPinkyProximal]) > 0
                 ? HandSide::kRight
                 : HandSide::kLeft;
  return rig;
}

void retargetMeshHand(const MeshHandRig& rig, const HandKinematics& kin, MeshSkinTransforms* out) {
  const auto& kp = kin.keypoints;
  const double ours_breadth =
      (kp[keypoint(HandKeypoint::kIndexMcp)] - kp[keypoint(HandKeypoint::kLittleMcp)]).norm();
  const double s_w = ours_breadth / rig.breadth_mm;
  auto scale = [&](int joint, double ours_length) {
    return Eigen::Vector3d(s_w, ours_length / rig.length[joint], s_w);
  };
  MeshSkinTransforms& t = *out;

  const RigidPose& palm = kin.cam_from_bone[static_cast<int>(HandBone::kPalm)];
  const Eigen::Vector3d& wrist = kp[keypoint(HandKeypoint::kWrist)];
  const double palm_length = (kp[keypoint(HandKeypoint::kMiddleMcp)] - wrist).norm();
  t[kMeshWrist] = makeTransform(palm.rotation, wrist, scale(kMeshWrist, palm_length),
                                rig.canonical[kMeshWrist], rig.origin[kMeshWrist]);

  for (int f = 0; f < kHandNumFingers; ++f) {
    const int first = firstMeshJoint(f);
    // Phalanges (and the thumb's metacarpal): onto our bone k of finger f, joint to joint.
    const int num_bones = 3;
    const int mesh_first_bone = f == 0 ? first : first + 1;
    for (int k = 0; k < num_bones; ++k) {
      const int j = mesh_first_bone + k;
      const RigidPose& bone = kin.cam_from_bone[1 + 3 * f + k];
      const Eigen::Vector3d& a = kp[1 + 4 * f + k];
      const double length = (kp[2 + 4 * f + k] - a).norm();
      t[j] = makeTransform(bone.rotation, a, scale(j, length), rig.canonical[j], rig.origin[j]);
    }
    t[mesh_first_bone + num_bones] = t[mesh_first_bone + num_bones - 1];  // the tip
    if (f == 0) continue;
    // A finger's metacarpal: its base carried by the palm, turned (least rotation from its
    // bind orientation relative to the wrist, which keeps the palm's arch) to reach our MCP.
    const Eigen::Vector3d a = t[kMeshWrist].linear * rig.origin[first] + t[kMeshWrist].offset;
    const Eigen::Vector3d b = kp[1 + 4 * f];
    const Eigen::Matrix3d carried =
        palm.rotation * rig.canonical[kMeshWrist].transpose() * rig.canonical[first];
    const Eigen::Matrix3d turn =
        Eigen::Quaterniond::FromTwoVectors(carried.col(1), b - a).toRotationMatrix();
    t[first] = makeTransform(turn * carried, a, scale(first, (b - a).norm()), rig.canonical[first],
                             rig.origin[first]);
  }
}

void skinMeshHand(const MeshHandData& mesh, const MeshSkinTransforms& transforms,
                  std::vector<Eigen::Vector3d>* positions, std::vector<Eigen::Vector3d>* normals) {
  const std::size_t n = mesh.positions.size();
  positions->resize(n);
  normals->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (std::size_t c = 0; c < 4; ++c) {
      const float w = mesh.weights[i][c];
      if (w == 0) continue;
      const SkinTransform& t = transforms[mesh.joints[i][c]];
      p += w * (t.linear * mesh.positions[i] + t.offset);
      q += w * (t.normal * mesh.normals[i]);
    }
    (*positions)[i] = p;
    const double length = q.norm();
    (*normals)[i] = length > 0 ? Eigen::Vector3d(q / length) : q;
  }
}

}  // namespace hotrack::internal

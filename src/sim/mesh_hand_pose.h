// Retargeting our 26-DOF hand poses onto the skinned WebXR hand mesh, and its linear blend
// skinning. Private to src/sim.
//
// Each mesh joint gets a canonical bind frame in our bone convention (origin at the joint, +y
// along its bone toward the next joint, +z toward the palm side, x = y × z), built from the
// bind pose: +y from the joint positions, +z from WebXR's joint orientation (−y points into
// the palm). Posing maps that frame onto the corresponding bone frame of our forward
// kinematics, scaled along the bone so that the mesh joint at each end lands on our joint, and
// across it by the ratio of the hands' breadths:
//   skin_j = T(our joint) · R(our bone) · diag(s_w, ours / mesh length, s_w) · R(canonical_j)ᵀ
//            · T(−mesh joint).
// A distal phalanx runs to the mesh's fingertip skin, which lands on our tip keypoint.
// Mesh → our bones: wrist → palm; thumb metacarpal, proximal, distal → thumb metacarpal (CMC),
// proximal (MCP), distal (IP); finger proximal, intermediate, distal → proximal (MCP), middle
// (PIP), distal (DIP); tips → their distal bone. Our model has no finger metacarpals: each
// finger's mesh metacarpal is a bone from where the palm carries its base to our MCP joint,
// rolled with the palm. Where the two palms differ, the skin between the wrist and the thumb
// metacarpal (the thenar eminence) and between the wrist and the knuckles stretches: the
// default hand's CMC lies 17.6 mm from where the mesh's palm puts its thumb base, its MCPs 0 to
// 12.7 mm from the mesh's knuckles (tests/sim/mesh_hand_pose_test.cc).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "hotrack/hand_model.h"
#include "hotrack/scene.h"
#include "sim/mesh_hand.h"

namespace hotrack::internal {

/// p_cam = linear · p_bind + offset for a point moved by one joint alone (linear scales).
struct SkinTransform {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Matrix3d normal = Eigen::Matrix3d::Identity();  ///< linear⁻ᵀ, for normals
};

using MeshSkinTransforms = std::array<SkinTransform, kMeshHandNumJoints>;

/// What retargeting needs of the bind pose, computed once per mesh.
struct MeshHandRig {
  std::array<Eigen::Matrix3d, kMeshHandNumJoints> canonical;  ///< bind_from_canonical rotation
  std::array<Eigen::Vector3d, kMeshHandNumJoints> origin;     ///< the joint, bind frame, mm
  /// To the next joint, mm; a distal phalanx (and its tip): to the fingertip's skin, the farthest
  /// vertex along it, since our tip keypoint is on the surface.
  std::array<double, kMeshHandNumJoints> length{};
  double breadth_mm = 0;             ///< index to pinky proximal joint (our MCPs), mm
  HandSide side = HandSide::kRight;  ///< from the thumb's side of the palm
};

/// The canonical frames of `mesh`. Error when the bind pose is degenerate (coincident joints,
/// a bone along its own palm-side axis).
Expected<MeshHandRig> buildMeshHandRig(const MeshHandData& mesh);

/// The skin transforms that pose the mesh like `kinematics`, the forward kinematics of a hand
/// model of the rig's side (a left model needs the left mesh); sized by its keypoints.
void retargetMeshHand(const MeshHandRig& rig, const HandKinematics& kinematics,
                      MeshSkinTransforms* out);

/// Linear blend skinning: the posed vertices and unit normals, camera frame, mm. Reuses the
/// outputs' capacity.
void skinMeshHand(const MeshHandData& mesh, const MeshSkinTransforms& transforms,
                  std::vector<Eigen::Vector3d>* positions, std::vector<Eigen::Vector3d>* normals);

}  // namespace hotrack::internal

// A skinned hand mesh read from glTF 2.0 binary (.glb): the WebXR generic hand
// (models/meshes/webxr-generic-hand), whose skin has the 25 joints of the WebXR Hand Input
// specification. The renderer poses it with our 26-DOF hand poses (mesh_hand_pose.h) as a
// second hand geometry, unlike the capsule hand. Private to src/sim.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hotrack/pose.h"
#include "hotrack/status.h"

namespace hotrack::internal {

/// The WebXR hand joints, in the order of the specification's XRHandJoint enum: the wrist,
/// then per finger (thumb, index, middle, ring, pinky) its joints from the palm out. The thumb
/// has no intermediate phalanx: 4 joints; the other fingers 5.
inline constexpr int kMeshHandNumJoints = 25;
inline constexpr int kMeshWrist = 0;
/// The first joint of finger f (0 thumb … 4 pinky): its metacarpal. The next ones are its
/// phalanges, the last (firstMeshJoint(f + 1) − 1) its tip.
constexpr int firstMeshJoint(int finger) { return finger == 0 ? 1 : 5 * finger; }

/// "wrist", "thumb-metacarpal", …, "pinky-finger-tip"; "unknown" outside 0–24.
const char* meshJointName(int joint);

/// A triangle mesh with a linear-blend skin, in millimetres in the file's own (bind) frame.
struct MeshHandData {
  std::vector<Eigen::Vector3d> positions;  ///< bind pose, mm
  std::vector<Eigen::Vector3d> normals;    ///< unit
  std::vector<std::array<int, 3>> triangles;
  /// Per vertex: four joints (our WebXR order above, not the file's skin order) and their
  /// weights (>= 0, summing to 1).
  std::vector<std::array<std::uint8_t, 4>> joints;
  std::vector<std::array<float, 4>> weights;
  /// Per triangle: a PartLabel value (palm, thumb … little), from the skin weights.
  std::vector<std::uint8_t> triangle_labels;
  /// mesh_from_joint in the bind pose (the inverse of each inverse bind matrix), mm. WebXR's
  /// joint frames: −z along the bone toward the tip, +y out of the back of the hand.
  std::array<RigidPose, kMeshHandNumJoints> bind_from_joint;
  /// The anatomical parent of each joint (−1 for the wrist): the file's node tree may be flat.
  std::array<int, kMeshHandNumJoints> parents{};
};

/// Reads a .glb. Errors name the path and what was wrong: a missing file (not found), a file
/// tinygltf cannot parse (truncated, not glTF), no mesh or no triangles, no skin, a joint name
/// that is not a WebXR hand joint or a joint missing, accessors of the wrong type or out of
/// their buffers, vertex indices or joint indices out of range.
Expected<MeshHandData> loadMeshHand(const std::string& path);

/// Reflects the mesh across its x = 0 plane (positions, normals, bind frames as M·R·M with
/// M = diag(−1, 1, 1), so they stay rotations; triangle winding reversed): the other hand.
void mirrorMeshHand(MeshHandData* mesh);

}  // namespace hotrack::internal

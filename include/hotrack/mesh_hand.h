// hotrack/mesh_hand.h — a skinned triangle-mesh hand for the renderer (render.h), a second hand
// geometry besides the capsule hand: a glTF 2.0 binary (.glb) whose skin has the 25 joints of
// the WebXR Hand Input specification ("wrist", "thumb-metacarpal" … "pinky-finger-tip"), such
// as the WebXR generic hand shipped in models/meshes/webxr-generic-hand (MIT).
//
// The renderer poses it with the scene's hand model and pose: every mesh bone follows the
// corresponding bone of the model's forward kinematics, stretched so that the mesh's joints
// land on the model's joints and its fingertips on the model's tip keypoints, and widened by
// the ratio of the palms' breadths; so a perturbed or scaled HandModelSpec varies the mesh
// hand's shape too. Part labels come from the skin weights (the thenar eminence is thumb).
#pragma once

#include <memory>
#include <string>

#include "hotrack/export.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack::internal {
struct MeshHandAccess;
}  // namespace hotrack::internal

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// A loaded mesh hand. Immutable; copies share their (read-only) data and may be used from
/// several threads at once.
class HOTRACK_EXPORT MeshHand {
 public:
  /// Reads a .glb. Errors name the path and what was wrong: a missing file (not found), a file
  /// that is not glTF binary or is truncated, no skinned triangle mesh, no skin, a skin joint
  /// that is not a WebXR hand joint or a joint missing, data out of range (parse errors).
  static Expected<MeshHand> load(const std::string& path);

  /// The hand the mesh shows, found from its geometry; a left HandModel needs a left mesh.
  HandSide side() const;
  /// The same mesh reflected across a plane: the other hand (its side() is the other one).
  /// For the other side of a mesh shipped for one side only; a shipped pair (left.glb,
  /// right.glb) may differ slightly from each other's reflection.
  MeshHand mirrored() const;
  int vertexCount() const;
  int triangleCount() const;

 private:
  friend struct ::hotrack::internal::MeshHandAccess;
  struct Impl;
  explicit MeshHand(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

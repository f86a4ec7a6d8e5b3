// The built form of a HandModel: the spec turned into the tables the forward kinematics runs
// on (scaled, mirrored for a left hand, names resolved to indices). Private to src/model.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "hotrack/hand_model.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

// The fixed skeleton: what each bone is called, hangs from and is moved by.
struct HandBoneTopology {
  const char* name;
  int parent;  // -1 for the palm
  int finger;  // -1 for the palm, else HandFinger
  int num_dofs;
  // dof[0] is the outer rotation (abduction of a two-DOF joint, else the flexion), dof[1] the
  // inner one (the flexion of a two-DOF joint).
  std::array<int, 2> dof;
  std::array<bool, 2> is_abduction;
};

/// The 16 bones in HandBone order.
const std::array<HandBoneTopology, kHandNumBones>& handBoneTopology();

/// Bone index for a name, or -1.
int findHandBone(const std::string& name);

struct HandModel::Impl {
  /// Builds the tables of a valid description (checked only by a debug assertion).
  static std::shared_ptr<const Impl> build(const HandModelSpec& spec);

  HandModelSpec spec;  // bones in HandBone order

  struct Bone {
    int parent = -1;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();    // base joint in the parent frame, mm
    Eigen::Matrix3d rest = Eigen::Matrix3d::Identity();  // parent_from_bone at zero angles
    int num_dofs = 0;
    std::array<int, 2> dof{};  // as in HandBoneTopology
    // The joint axes are coordinate axes of the bone frame: axis_index (0 x, 2 z) with a sign,
    // so a joint rotation only mixes two columns of the frame (cheap and exact).
    std::array<int, 2> axis_index{};
    std::array<double, 2> axis_sign{};
    double length = 0;  // mm, scaled
  };
  std::array<Bone, kHandNumBones> bones;

  // The joint-angle DOFs on each bone's chain to the palm, outermost (palm side) first.
  std::array<std::array<int, 4>, kHandNumBones> chain{};
  std::array<int, kHandNumBones> chain_size{};

  // A point rigidly attached to a bone: keypoints 0–20, then Gaussian centres 21–50.
  struct Point {
    int bone = 0;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in the bone frame, mm, scaled, mirrored
  };
  std::array<Point, kHandNumPoints> points;

  std::array<HandGaussianInfo, kHandNumGaussians> gaussians;
  std::array<int, kHandNumFingers> fingertip_gaussian{};
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

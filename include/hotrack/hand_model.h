// hotrack/hand_model.h — the articulated hand of Sridhar et al., ECCV 2016, §5: a kinematic
// skeleton with |X_h| = 26 degrees of freedom, N_h = 30 isotropic Gaussians rigidly attached to
// its bones, forward kinematics with analytic Jacobians, and the hand model file (YAML).
//
// Hand-local frame (the palm bone's frame), the same for both hands:
//   origin  the wrist centre;
//   +y      from the wrist toward the middle finger's MCP joint (the fingers' direction at rest);
//   +z      the palm normal, pointing out of the palm (the volar side, where fingers curl to);
//   +x      = y × z: toward the thumb on a right hand, toward the little finger on a left hand.
// At rest (all 20 angles 0) the four fingers are straight and parallel to +y in the palm plane
// z = 0, and the thumb is straight, in the palm plane, 45° from +y toward the thumb side.
//
// Left and right: every geometric value of a model (file or HandModelSpec) is given for a RIGHT
// hand. A left hand is that hand reflected across its local x = 0 plane, applied when the model
// is built: the same joint angles give the mirrored pose, i.e. for every pose
//   p_left = t + R·M·Rᵀ·(p_right − t),  M = diag(−1, 1, 1).
//
// Joint axes, in the frame of the bone they move (right hand; mirrored for a left hand):
//   flexion   about the bone's +x: positive curls the bone toward its +z (toward the palm);
//   abduction about the bone's −z: positive turns a finger toward the thumb side (radially).
// A two-DOF joint (thumb CMC, finger MCP) is parent_from_bone = T(origin)·R_rest·Rot(abduction)·
// Rot(flexion): abduction about the fixed axis first, flexion about the abducted one.
// The thumb metacarpal's rest rotation also turns it 60° about its own axis (pronation), so its
// flexion curls it across the palm (toward the little finger and the palm side), as in a real
// thumb, and its "abduction" is palmar abduction (away from the palm plane).
//
// Millimetres and radians; the camera frame is x right, y down, z forward.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hotrack/export.h"
#include "hotrack/pose.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

// ---- Sizes ----

inline constexpr int kHandNumDofs = 26;       ///< |X_h| (§5)
inline constexpr int kHandNumGlobalDofs = 6;  ///< translation, then rotation increment
inline constexpr int kHandNumAngles = 20;     ///< joint angles, DOFs 6 to 25
inline constexpr int kHandNumBones = 16;      ///< palm + 3 per finger (thumb metacarpal moves)
inline constexpr int kHandNumKeypoints = 21;  ///< wrist + 4 per finger
inline constexpr int kHandNumGaussians = 30;  ///< N_h (§5)
inline constexpr int kHandNumFingers = 5;     ///< thumb, index, middle, ring, little
/// Points with a Jacobian in HandKinematics: the keypoints, then the Gaussian centres.
inline constexpr int kHandNumPoints = kHandNumKeypoints + kHandNumGaussians;

// ---- The 26 parameters, in their fixed order ----

/// The hand's degrees of freedom, in the order of HandPose::toVector() and of every increment
/// and Jacobian column. 0–2: translation of the wrist in the camera frame (mm); 3–5: rotation
/// increment about the camera axes (rad, see HandPose::applyIncrement); 6–25: joint angles (rad).
enum class HandDof : int {
  kTranslationX = 0,
  kTranslationY,
  kTranslationZ,
  kRotationX,
  kRotationY,
  kRotationZ,
  kThumbCmcFlexion,  // 6
  kThumbCmcAbduction,
  kThumbMcpFlexion,
  kThumbIpFlexion,
  kIndexMcpFlexion,  // 10
  kIndexMcpAbduction,
  kIndexPipFlexion,
  kIndexDipFlexion,
  kMiddleMcpFlexion,  // 14
  kMiddleMcpAbduction,
  kMiddlePipFlexion,
  kMiddleDipFlexion,
  kRingMcpFlexion,  // 18
  kRingMcpAbduction,
  kRingPipFlexion,
  kRingDipFlexion,
  kLittleMcpFlexion,  // 22
  kLittleMcpAbduction,
  kLittlePipFlexion,
  kLittleDipFlexion,  // 25
};

/// The index of a DOF in a 26-vector.
constexpr int dofIndex(HandDof dof) { return static_cast<int>(dof); }
/// The index of a joint-angle DOF in HandPose::angles (dofIndex − 6). Precondition: dof >= 6.
constexpr int angleIndex(HandDof dof) { return static_cast<int>(dof) - kHandNumGlobalDofs; }

/// "translation_x", …, "rotation_z", "thumb_cmc_flexion", …, "little_dip_flexion"; the keys of
/// the `limits` map in a model file. "unknown" outside 0–25.
HOTRACK_EXPORT const char* handDofName(int dof);

enum class HandFinger : int { kThumb = 0, kIndex, kMiddle, kRing, kLittle };

/// "thumb", "index", "middle", "ring", "little".
HOTRACK_EXPORT const char* handFingerName(HandFinger finger);
/// The part label of a finger (PartLabel::kThumb … kLittle).
HOTRACK_EXPORT PartLabel handFingerPart(HandFinger finger);

/// The bones, parents before children. Bone 1 + 3f + k is bone k (0 proximal-most) of finger f.
enum class HandBone : int {
  kPalm = 0,
  kThumbMetacarpal,
  kThumbProximal,
  kThumbDistal,
  kIndexProximal,
  kIndexMiddle,
  kIndexDistal,
  kMiddleProximal,
  kMiddleMiddle,
  kMiddleDistal,
  kRingProximal,
  kRingMiddle,
  kRingDistal,
  kLittleProximal,
  kLittleMiddle,
  kLittleDistal,
};

/// "palm", "thumb_metacarpal", "thumb_proximal", "thumb_distal", "index_proximal",
/// "index_middle", "index_distal", … "little_distal"; "unknown" outside 0–15.
HOTRACK_EXPORT const char* handBoneName(HandBone bone);

/// The 21 keypoints: the wrist, then per finger (thumb, index, middle, ring, little) its four
/// joints from the palm out: thumb CMC, MCP, IP, tip; finger MCP, PIP, DIP, tip.
enum class HandKeypoint : int {
  kWrist = 0,
  kThumbCmc,
  kThumbMcp,
  kThumbIp,
  kThumbTip,
  kIndexMcp,
  kIndexPip,
  kIndexDip,
  kIndexTip,
  kMiddleMcp,
  kMiddlePip,
  kMiddleDip,
  kMiddleTip,
  kRingMcp,
  kRingPip,
  kRingDip,
  kRingTip,
  kLittleMcp,
  kLittlePip,
  kLittleDip,
  kLittleTip,
};

/// The keypoint of a fingertip: 4, 8, 12, 16, 20.
constexpr int fingertipKeypoint(HandFinger finger) { return 4 + 4 * static_cast<int>(finger); }

// ---- Pose ----

/// The 26 hand parameters. Stored as a rotation matrix (not three angles) so that the
/// optimiser's increments have no singularity anywhere (see applyIncrement).
/// Invariant: rotation is orthonormal with determinant +1 (applyIncrement keeps it so).
struct HOTRACK_EXPORT HandPose {
  /// The wrist centre (hand-local origin) in the camera frame, mm.
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  /// cam_from_hand rotation: p_cam = rotation · p_hand + translation.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  /// The 20 joint angles in rad, DOFs 6 to 25 in order (angles[i] is DOF 6 + i). Default 0:
  /// the rest pose. Not clamped here: limits are a soft prior (Eq. 8); see HandModel::clamped.
  std::array<double, kHandNumAngles> angles{};

  /// Applies an increment δ of 26 values (the order of HandDof):
  ///   translation ← translation + δ[0..2]             (mm, camera axes)
  ///   rotation    ← exp([δ[3..5]]×) · rotation        (rad, axis-angle about camera axes,
  ///                                                    left-multiplied: turns the hand about
  ///                                                    its wrist; re-orthonormalised)
  ///   angles[i]   ← angles[i] + δ[6 + i]
  /// Every Jacobian of this library is with respect to this δ at δ = 0.
  /// Error (pose unchanged) when delta is null or a value is not finite; names "delta[i]".
  Status applyIncrement(const double* delta);

  /// (translation, axis-angle vector of rotation with angle in [0, π], angles).
  std::array<double, kHandNumDofs> toVector() const;
  /// The inverse of toVector (the rotation from the axis-angle vector v[3..5]).
  static HandPose fromVector(const std::array<double, kHandNumDofs>& v);
};

// ---- Model description (what a model file holds) ----

/// Lower and upper limit of one joint angle, rad. Invariant of a valid model: lower <= upper.
struct HandAngleLimit {
  double lower = 0;
  double upper = 0;
};

/// The anatomical limits of the 20 joint angles used by the default model, indexed like
/// HandPose::angles. Approximate population values; the sources are cited in hand_defaults.cc:
/// fingers after Lin, Wu & Huang 2000 (who follow Lee & Kunii 1995), thumb and MCP
/// hyperextension after the normal range-of-motion values of the American Society for Surgery
/// of the Hand. All contain 0 (the rest pose).
HOTRACK_EXPORT std::array<HandAngleLimit, kHandNumAngles> defaultHandAngleLimits();

/// The ranges HandModelSpec::validate accepts (at scale 1), generous around a human hand (bones
/// 10–100 mm, sigmas 5–40 mm) and small enough to keep the kinematics and energies finite.
inline constexpr double kHandMinBoneMm = 1.0;      ///< HandBoneSpec length_mm, width_mm
inline constexpr double kHandMaxBoneMm = 500.0;    ///< HandBoneSpec length_mm, width_mm
inline constexpr double kHandMaxOffsetMm = 500.0;  ///< |each coordinate| of origin_mm, offset_mm
inline constexpr double kHandMaxRestRotationRad = 6.283185307179586;  ///< |rest_rotation|: 2π
inline constexpr double kHandMinSigmaMm = 0.1;     ///< HandGaussianSpec sigma_mm
inline constexpr double kHandMaxSigmaMm = 200.0;   ///< HandGaussianSpec sigma_mm

/// One bone, for a RIGHT hand at scale 1 (the model's scale multiplies every length).
struct HOTRACK_EXPORT HandBoneSpec {
  std::string name;    ///< a handBoneName(); each of the 16 exactly once
  std::string parent;  ///< the parent bone's name; "none" for the palm. The tree is fixed
                       ///< (the 26 DOFs need it): a phalanx hangs from the previous bone of its
                       ///< finger, the thumb metacarpal and the finger proximal phalanges from
                       ///< the palm.
  /// mm, in [1, 500]. A phalanx: from its base joint to the next joint (the distal one: to the
  /// fingertip) along its +y. The palm: wrist centre to the middle MCP (descriptive only: the
  /// joints on the palm are placed by their `origin`).
  double length_mm = 0;
  /// mm, in [1, 500]: the bone's thickness including soft tissue (the palm: its breadth at the
  /// MCPs). Descriptive; the default Gaussians' sigmas are half of it.
  double width_mm = 0;
  /// Bones attached to the palm only: their base joint in the palm frame, mm, each coordinate
  /// within ±500. Every other bone starts at its parent's end, (0, parent length, 0), and must
  /// leave this zero.
  Eigen::Vector3d origin_mm = Eigen::Vector3d::Zero();
  /// Bones attached to the palm only: the bone frame at zero angles relative to the palm, as an
  /// axis-angle vector (rad), angle (norm) at most 2π. Other bones are collinear with their
  /// parent at rest: zero.
  Eigen::Vector3d rest_rotation = Eigen::Vector3d::Zero();
};

/// One of the 30 Gaussians, for a RIGHT hand at scale 1.
struct HOTRACK_EXPORT HandGaussianSpec {
  std::string bone;                                     ///< the bone it is rigidly attached to
  /// Centre in the bone frame, mm; each coordinate within ±500.
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();
  /// mm, in [0.1, 200]; about the centre's distance to the hand's surface (§5).
  double sigma_mm = 1;
  /// kPalm for the palm, the finger's label for its bones (thumb metacarpal: kThumb); must
  /// match the bone (the semantic term E_s, Eq. 6–7, compares it with the data labels).
  PartLabel part = PartLabel::kPalm;
  /// Exactly one per finger: the Gaussian farthest out (largest offset y) on its distal bone;
  /// the contact term E_c (Eq. 10) pairs these with object Gaussians.
  bool fingertip = false;
};

/// Everything a hand model file holds. HandModel::create validates and builds it.
struct HOTRACK_EXPORT HandModelSpec {
  HandSide side = HandSide::kRight;
  double scale = 1.0;  ///< uniform size factor on every length and sigma; [0.3, 3], default 1
  std::vector<HandBoneSpec> bones;                      ///< 16, any order (created: HandBone order)
  std::array<HandAngleLimit, kHandNumAngles> limits{};  ///< rad, indexed like HandPose::angles
  std::vector<HandGaussianSpec> gaussians;              ///< exactly 30 (§5: N_h = 30)

  /// The default adult hand (wrist to middle fingertip 185 mm at scale 1, breadth 82 mm); its
  /// values and their sources are in hand_defaults.cc. Not validated (scale is taken as given).
  static HandModelSpec defaults(HandSide side = HandSide::kRight, double scale = 1.0);

  /// ok, or an invalid-argument error naming the key: "scale", "bones[3].length",
  /// "bones[5].parent", "limits.index_pip_flexion", "gaussians", "gaussians[7].part", …
  Status validate() const;
};

HOTRACK_EXPORT bool operator==(const HandBoneSpec& a, const HandBoneSpec& b);
HOTRACK_EXPORT bool operator==(const HandGaussianSpec& a, const HandGaussianSpec& b);
HOTRACK_EXPORT bool operator==(const HandModelSpec& a, const HandModelSpec& b);
inline bool operator!=(const HandModelSpec& a, const HandModelSpec& b) { return !(a == b); }

// ---- Built model ----

/// What the tracker needs to know of one Gaussian of a built model.
struct HandGaussianInfo {
  HandBone bone = HandBone::kPalm;
  PartLabel part = PartLabel::kPalm;
  bool fingertip = false;
  double sigma_mm = 1;  ///< scaled by the model's scale
  /// Bit d set iff joint-angle DOF d (6–25) moves this Gaussian: the angles on its bone's
  /// chain to the palm. The global DOFs 0–5 are never included: this is the set H_i of the
  /// occlusion prior E_o (Eq. 11). Palm Gaussians have 0.
  std::uint32_t dof_mask = 0;
  bool movedBy(int dof) const { return dof >= 0 && dof < 32 && ((dof_mask >> dof) & 1u) != 0; }
};

/// ∂p/∂δ of one point: 3 rows (x, y, z in mm), 26 columns (the DOFs, w.r.t. the increment of
/// HandPose::applyIncrement at δ = 0). A view into HandKinematics; unaligned, column-major.
using HandPointJacobian = Eigen::Map<const Eigen::Matrix<double, 3, kHandNumDofs>>;

/// The output of HandModel::evaluate, reused from call to call: once it has held Jacobians it
/// does not allocate again. All positions in the camera frame, mm.
class HOTRACK_EXPORT HandKinematics {
 public:
  std::array<Eigen::Vector3d, kHandNumKeypoints> keypoints;  ///< order of HandKeypoint
  /// The 30 Gaussians (centre, scaled sigma, weight 1), order of the model's gaussians.
  std::array<IsotropicGaussian, kHandNumGaussians> gaussians;
  /// cam_from_bone for each bone (order of HandBone): a bone's frame has its origin at the
  /// bone's base joint and +y along the bone.
  std::array<RigidPose, kHandNumBones> cam_from_bone;

  /// The tip keypoint of a finger.
  const Eigen::Vector3d& fingertip(HandFinger finger) const {
    return keypoints[fingertipKeypoint(finger)];
  }
  /// True after an evaluate with with_jacobians = true, until the next evaluate without.
  bool hasJacobians() const { return has_jacobians_; }
  /// ∂keypoints[k]/∂δ. Precondition: hasJacobians(), 0 <= k < 21.
  HandPointJacobian keypointJacobian(int k) const;
  /// ∂gaussians[g].mean/∂δ. Precondition: hasJacobians(), 0 <= g < 30.
  HandPointJacobian gaussianJacobian(int g) const;
  /// All 51 Jacobians in one block: point p (keypoints 0–20, then Gaussians 21–50) at
  /// data + 78·p, column-major 3×26. Null before the first evaluate with Jacobians.
  const double* jacobianData() const { return jacobians_.empty() ? nullptr : jacobians_.data(); }

 private:
  friend class HandModel;
  std::vector<double> jacobians_;  // kHandNumPoints · 3 · kHandNumDofs
  bool has_jacobians_ = false;
};

/// A validated hand model, built for fast forward kinematics. Immutable; copies share their
/// (read-only) data, so a copy is cheap and copies may be used from several threads at once.
class HOTRACK_EXPORT HandModel {
 public:
  /// The default right hand at scale 1.
  HandModel();

  /// Validates `spec` (errors name the key, see HandModelSpec::validate) and builds it.
  static Expected<HandModel> create(const HandModelSpec& spec);
  /// HandModelSpec::defaults(side, scale), built; an error only when scale is outside [0.3, 3].
  static Expected<HandModel> defaultModel(HandSide side = HandSide::kRight, double scale = 1.0);

  /// Reads a model file (YAML or JSON through cv::FileStorage). Errors name the file and the
  /// key: missing key, wrong type, non-numeric value, and everything validate() rejects; a
  /// malformed, truncated, binary or empty file is a parse error, never a crash.
  static Expected<HandModel> load(const std::string& path);
  /// Writes the model file: JSON when the path ends in .json, YAML whatever else it ends in (never
  /// XML, which load() does not read). save → load gives an equal spec.
  Status save(const std::string& path) const;

  /// The description it was built from, bones in HandBone order.
  const HandModelSpec& spec() const;
  HandSide side() const { return spec().side; }
  double scale() const { return spec().scale; }

  /// The limits of joint angle i (0–19, like HandPose::angles). Precondition: 0 <= i < 20.
  const HandAngleLimit& limit(int i) const { return spec().limits[i]; }
  /// The pose with every joint angle clamped into its limits (translation, rotation unchanged).
  HandPose clamped(const HandPose& pose) const;
  /// True if every joint angle lies within its limits (inclusive).
  bool withinLimits(const HandPose& pose) const;

  /// Gaussian g (0–29). Precondition: 0 <= g < 30.
  const HandGaussianInfo& gaussian(int g) const;
  /// The index of a finger's fingertip Gaussian.
  int fingertipGaussian(HandFinger finger) const;
  /// A bone's length in mm, scaled.
  double boneLength(HandBone bone) const;

  /// Forward kinematics of `pose` into `out`: keypoints, Gaussians, bone frames and, if
  /// with_jacobians, the 3×26 Jacobian of every keypoint and Gaussian centre. Angles outside
  /// the limits are evaluated as given (the limits are a soft prior, Eq. 8). Error (out
  /// untouched) when out is null or the pose is not finite or its rotation is not a rotation.
  Status evaluate(const HandPose& pose, HandKinematics* out, bool with_jacobians) const;

 private:
  struct Impl;
  explicit HandModel(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

// ---- Viewpoints (§3, "Viewpoint Selection") ----

/// The four viewpoint classes of the forests: the side of the hand that faces the camera.
enum class HandViewpoint { kFront = 0, kBack = 1, kThumbSide = 2, kLittleSide = 3 };
inline constexpr int kNumHandViewpoints = 4;

/// "front" (the palm faces the camera), "back", "thumb", "little".
HOTRACK_EXPORT const char* handViewpointName(HandViewpoint viewpoint);
/// The class of a hand pose: which of the palm normal (+z, front), its opposite (back), the
/// thumb side and the little-finger side points most toward the camera (from the palm's centre,
/// half the palm bone along the hand's y, ignoring the component along the fingers).
HOTRACK_EXPORT HandViewpoint classifyHandViewpoint(const HandModel& model, const HandPose& pose);
/// The same from the hand's rotation cam_from_hand and its palm centre in the camera frame,
/// mm, for a hand of `side`.
HOTRACK_EXPORT HandViewpoint viewpointOf(const Eigen::Matrix3d& cam_from_hand,
                                         const Eigen::Vector3d& palm_centre_mm, HandSide side);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

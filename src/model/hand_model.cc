// The fixed 26-DOF skeleton, validation of a hand model description, and building it into
// the tables the forward kinematics (hand_kinematics.cc) runs on.
#include "hotrack/hand_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

#include "model/hand_model_impl.h"
#include "core/number_text.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

using internal::numberText;

const char* const kDofNames[kHandNumDofs] = {
    "translation_x",      "translation_y",      "translation_z",      "rotation_x",
    "rotation_y",         "rotation_z",         "thumb_cmc_flexion",  "thumb_cmc_abduction",
    "thumb_mcp_flexion",  "thumb_ip_flexion",   "index_mcp_flexion",  "index_mcp_abduction",
    "index_pip_flexion",  "index_dip_flexion",  "middle_mcp_flexion", "middle_mcp_abduction",
    "middle_pip_flexion", "middle_dip_flexion", "ring_mcp_flexion",   "ring_mcp_abduction",
    "ring_pip_flexion",   "ring_dip_flexion",   "little_mcp_flexion", "little_mcp_abduction",
    "little_pip_flexion", "little_dip_flexion",
};

const char* const kBoneNames[kHandNumBones] = {
    "palm",           "thumb_metacarpal", "thumb_proximal", "thumb_distal",
    "index_proximal", "index_middle",     "index_distal",   "middle_proximal",
    "middle_middle",  "middle_distal",    "ring_proximal",  "ring_middle",
    "ring_distal",    "little_proximal",  "little_middle",  "little_distal",
};

std::string boneKey(std::size_t i, const std::string& field) {
  return "bones[" + std::to_string(i) + "]." + field;
}
std::string gaussianKey(std::size_t i, const std::string& field) {
  return "gaussians[" + std::to_string(i) + "]." + field;
}

bool isFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

// The part a bone belongs to.
PartLabel bonePart(int bone) {
  const int finger = handBoneTopology()[bone].finger;
  return finger < 0 ? PartLabel::kPalm : handFingerPart(static_cast<HandFinger>(finger));
}

bool isHandPart(PartLabel label) {
  return label == PartLabel::kPalm || label == PartLabel::kThumb || label == PartLabel::kIndex ||
         label == PartLabel::kMiddle || label == PartLabel::kRing || label == PartLabel::kLittle;
}

Status validateBones(const std::vector<HandBoneSpec>& bones) {
  const auto& topology = handBoneTopology();
  if (bones.size() != std::size_t(kHandNumBones))
    return invalidArgument("bones: " + std::to_string(bones.size()) +
                           " bones, expected 16 (the palm and 3 per finger)");
  std::array<int, kHandNumBones> seen_at;
  seen_at.fill(-1);
  for (std::size_t i = 0; i < bones.size(); ++i) {
    const HandBoneSpec& bone = bones[i];
    const int b = findHandBone(bone.name);
    if (b < 0)
      return invalidArgument(boneKey(i, "name") + ": unknown bone '" + bone.name +
                             "' (expected palm, thumb_metacarpal … little_distal)");
    if (seen_at[b] >= 0)
      return invalidArgument(boneKey(i, "name") + ": bone '" + bone.name +
                             "' appears twice (also bones[" + std::to_string(seen_at[b]) + "])");
    seen_at[b] = static_cast<int>(i);

    const int expected_parent = topology[b].parent;
    if (expected_parent < 0) {
      if (bone.parent != "none")
        return invalidArgument(boneKey(i, "parent") +
                               ": the palm is the root, its parent must be 'none', not '" +
                               bone.parent + "'");
    } else {
      const int parent = findHandBone(bone.parent);
      if (parent < 0)
        return invalidArgument(boneKey(i, "parent") + ": unknown parent bone '" + bone.parent +
                               "' of '" + bone.name + "'");
      if (parent != expected_parent)
        return invalidArgument(boneKey(i, "parent") + ": '" + bone.name + "' hangs from '" +
                               kBoneNames[expected_parent] +
                               "' in the fixed 26-DOF skeleton, not from '" + bone.parent + "'");
    }

    // Ranges: a human hand's bones are 10–100 mm long; the bounds leave room for any hand and
    // for scale, and keep the kinematics finite (1e300 made NaN only at track()).
    if (!std::isfinite(bone.length_mm) || bone.length_mm < kHandMinBoneMm ||
        bone.length_mm > kHandMaxBoneMm)
      return invalidArgument(boneKey(i, "length_mm") + " = " + numberText(bone.length_mm) + " ('" +
                             bone.name + "'): must be a length in [1, 500] mm");
    if (!std::isfinite(bone.width_mm) || bone.width_mm < kHandMinBoneMm ||
        bone.width_mm > kHandMaxBoneMm)
      return invalidArgument(boneKey(i, "width_mm") + " = " + numberText(bone.width_mm) + " ('" +
                             bone.name + "'): must be a width in [1, 500] mm");
    if (!isFinite(bone.origin_mm))
      return invalidArgument(boneKey(i, "origin_mm") + ": must be finite");
    if (bone.origin_mm.cwiseAbs().maxCoeff() > kHandMaxOffsetMm)
      return invalidArgument(boneKey(i, "origin_mm") + ": each coordinate must be within ±500 mm");
    if (!isFinite(bone.rest_rotation))
      return invalidArgument(boneKey(i, "rest_rotation") + ": must be finite");
    if (bone.rest_rotation.norm() > kHandMaxRestRotationRad)
      return invalidArgument(boneKey(i, "rest_rotation") + ": angle " +
                             numberText(bone.rest_rotation.norm()) +
                             " rad: must be at most 2 pi (one turn)");
    const bool on_palm = expected_parent == 0;
    if (!on_palm && (!bone.origin_mm.isZero(0) || !bone.rest_rotation.isZero(0))) {
      const std::string why = expected_parent < 0
                                  ? "the palm's frame is the hand-local frame"
                                  : "'" + bone.name + "' starts at the end of '" +
                                        kBoneNames[expected_parent] + "', collinear with it";
      return invalidArgument(boneKey(i, bone.origin_mm.isZero(0) ? "rest_rotation" : "origin_mm") +
                             ": must be zero (only bones attached to the palm have one): " + why);
    }
  }
  return Status();
}

Status validateLimits(const std::array<HandAngleLimit, kHandNumAngles>& limits) {
  constexpr double kPi = 3.14159265358979323846;
  for (int i = 0; i < kHandNumAngles; ++i) {
    const std::string key = std::string("limits.") + kDofNames[kHandNumGlobalDofs + i];
    const HandAngleLimit& l = limits[i];
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper))
      return invalidArgument(key + ": limits must be finite numbers (rad)");
    if (l.lower > l.upper)
      return invalidArgument(key + ": lower " + numberText(l.lower) + " > upper " +
                             numberText(l.upper) + " (rad)");
    if (l.lower < -kPi || l.upper > kPi)
      return invalidArgument(key + ": [" + numberText(l.lower) + ", " + numberText(l.upper) +
                             "] must lie within [-pi, pi] rad");
  }
  return Status();
}

Status validateGaussians(const std::vector<HandGaussianSpec>& gaussians) {
  const auto& topology = handBoneTopology();
  if (gaussians.size() != std::size_t(kHandNumGaussians))
    return invalidArgument("gaussians: " + std::to_string(gaussians.size()) +
                           " Gaussians, expected 30 (N_h = 30, paper §5)");
  std::array<int, kHandNumFingers> tip_at;
  tip_at.fill(-1);
  for (std::size_t i = 0; i < gaussians.size(); ++i) {
    const HandGaussianSpec& g = gaussians[i];
    const int b = findHandBone(g.bone);
    if (b < 0) return invalidArgument(gaussianKey(i, "bone") + ": unknown bone '" + g.bone + "'");
    if (!isFinite(g.offset_mm))
      return invalidArgument(gaussianKey(i, "offset_mm") + ": must be finite");
    if (g.offset_mm.cwiseAbs().maxCoeff() > kHandMaxOffsetMm)
      return invalidArgument(gaussianKey(i, "offset_mm") +
                             ": each coordinate must be within ±500 mm");
    if (!std::isfinite(g.sigma_mm) || g.sigma_mm < kHandMinSigmaMm || g.sigma_mm > kHandMaxSigmaMm)
      return invalidArgument(gaussianKey(i, "sigma_mm") + " = " + numberText(g.sigma_mm) +
                             ": must be a length in [0.1, 200] mm");
    if (!isHandPart(g.part))
      return invalidArgument(gaussianKey(i, "part") + ": '" + partLabelName(g.part) +
                             "' is not a hand part (palm, thumb, index, middle, ring, little)");
    if (g.part != bonePart(b))
      return invalidArgument(gaussianKey(i, "part") + ": '" + partLabelName(g.part) +
                             "' but its bone '" + g.bone + "' belongs to '" +
                             partLabelName(bonePart(b)) + "'");
    if (g.fingertip) {
      const int finger = topology[b].finger;
      if (finger < 0 || b != 3 + 3 * finger)
        return invalidArgument(gaussianKey(i, "fingertip") +
                               ": only a Gaussian on a distal bone can be a fingertip, not one "
                               "on '" +
                               g.bone + "'");
      if (tip_at[finger] >= 0)
        return invalidArgument(gaussianKey(i, "fingertip") + ": a second fingertip on the " +
                               handFingerName(static_cast<HandFinger>(finger)) +
                               " (also gaussians[" + std::to_string(tip_at[finger]) +
                               "]); exactly one per finger");
      tip_at[finger] = static_cast<int>(i);
    }
  }
  for (int f = 0; f < kHandNumFingers; ++f) {
    if (tip_at[f] < 0)
      return invalidArgument(std::string("gaussians: no fingertip Gaussian on the ") +
                             handFingerName(static_cast<HandFinger>(f)) +
                             " (exactly one per finger, on its distal bone)");
    const HandGaussianSpec& tip = gaussians[tip_at[f]];
    for (std::size_t i = 0; i < gaussians.size(); ++i) {
      if (gaussians[i].bone == tip.bone && gaussians[i].offset_mm.y() > tip.offset_mm.y())
        return invalidArgument(gaussianKey(tip_at[f], "fingertip") + ": gaussians[" +
                               std::to_string(i) + "] lies farther out on '" + tip.bone +
                               "'; the fingertip must be the distal-most Gaussian");
    }
  }
  return Status();
}

}  // namespace

// ---- names and the fixed skeleton ----

const char* handDofName(int dof) {
  return dof >= 0 && dof < kHandNumDofs ? kDofNames[dof] : "unknown";
}

const char* handFingerName(HandFinger finger) {
  switch (finger) {
    case HandFinger::kThumb: return "thumb";
    case HandFinger::kIndex: return "index";
    case HandFinger::kMiddle: return "middle";
    case HandFinger::kRing: return "ring";
    case HandFinger::kLittle: return "little";
  }
  return "unknown";
}

PartLabel handFingerPart(HandFinger finger) {
  switch (finger) {
    case HandFinger::kThumb: return PartLabel::kThumb;
    case HandFinger::kIndex: return PartLabel::kIndex;
    case HandFinger::kMiddle: return PartLabel::kMiddle;
    case HandFinger::kRing: return PartLabel::kRing;
    case HandFinger::kLittle: return PartLabel::kLittle;
  }
  return PartLabel::kPalm;
}

const char* handBoneName(HandBone bone) {
  const int b = static_cast<int>(bone);
  return b >= 0 && b < kHandNumBones ? kBoneNames[b] : "unknown";
}

const std::array<HandBoneTopology, kHandNumBones>& handBoneTopology() {
  static const std::array<HandBoneTopology, kHandNumBones> topology = [] {
    std::array<HandBoneTopology, kHandNumBones> t{};
    t[0] = {kBoneNames[0], -1, -1, 0, {0, 0}, {false, false}};
    for (int f = 0; f < kHandNumFingers; ++f) {
      // DOFs of finger f: 6 + 4f flexion of the first joint (thumb CMC, finger MCP), then its
      // abduction, then the flexion of the two further joints (the order of HandDof).
      const int first_dof = kHandNumGlobalDofs + 4 * f;
      const int b = 1 + 3 * f;
      t[b] = {kBoneNames[b], 0, f, 2, {first_dof + 1, first_dof}, {true, false}};
      t[b + 1] = {kBoneNames[b + 1], b, f, 1, {first_dof + 2, 0}, {false, false}};
      t[b + 2] = {kBoneNames[b + 2], b + 1, f, 1, {first_dof + 3, 0}, {false, false}};
    }
    return t;
  }();
  return topology;
}

int findHandBone(const std::string& name) {
  for (int b = 0; b < kHandNumBones; ++b) {
    if (name == kBoneNames[b]) return b;
  }
  return -1;
}

// ---- spec ----

Status HandModelSpec::validate() const {
  if (!std::isfinite(scale) || scale < 0.3 || scale > 3)
    return invalidArgument("scale = " + numberText(scale) + ": must be in [0.3, 3]");
  HOTRACK_RETURN_IF_ERROR(validateBones(bones));
  HOTRACK_RETURN_IF_ERROR(validateLimits(limits));
  return validateGaussians(gaussians);
}

bool operator==(const HandBoneSpec& a, const HandBoneSpec& b) {
  return a.name == b.name && a.parent == b.parent && a.length_mm == b.length_mm &&
         a.width_mm == b.width_mm && a.origin_mm == b.origin_mm &&
         a.rest_rotation == b.rest_rotation;
}

bool operator==(const HandGaussianSpec& a, const HandGaussianSpec& b) {
  return a.bone == b.bone && a.offset_mm == b.offset_mm && a.sigma_mm == b.sigma_mm &&
         a.part == b.part && a.fingertip == b.fingertip;
}

bool operator==(const HandModelSpec& a, const HandModelSpec& b) {
  if (a.side != b.side || a.scale != b.scale || a.bones != b.bones || a.gaussians != b.gaussians)
    return false;
  for (int i = 0; i < kHandNumAngles; ++i) {
    if (a.limits[i].lower != b.limits[i].lower || a.limits[i].upper != b.limits[i].upper)
      return false;
  }
  return true;
}

// ---- building ----

std::shared_ptr<const HandModel::Impl> HandModel::Impl::build(const HandModelSpec& input) {
  assert(input.validate().ok());
  const auto& topology = handBoneTopology();
  auto impl = std::make_shared<Impl>();
  Impl& m = *impl;

  // Bones in HandBone order, whatever order the description had.
  m.spec = input;
  for (const HandBoneSpec& bone : input.bones) m.spec.bones[findHandBone(bone.name)] = bone;

  // A left hand is the right one reflected by M = diag(−1, 1, 1) in the hand-local frame:
  // points p → M p, rotations R → M R M, rotation axes a → det(M)·M a = −M a (axes are axial
  // vectors). So abduction (about −z) flips to +z and flexion (about +x) stays.
  const bool left = input.side == HandSide::kLeft;
  const Eigen::Matrix3d mirror =
      left ? Eigen::Vector3d(-1, 1, 1).asDiagonal().toDenseMatrix() : Eigen::Matrix3d::Identity();
  const double s = input.scale;

  for (int b = 0; b < kHandNumBones; ++b) {
    const HandBoneSpec& spec = m.spec.bones[b];
    const HandBoneTopology& top = topology[b];
    Bone& bone = m.bones[b];
    bone.parent = top.parent;
    bone.length = spec.length_mm * s;
    if (top.parent == 0) {
      bone.origin = mirror * spec.origin_mm * s;
      const double angle = spec.rest_rotation.norm();
      Eigen::Matrix3d rest = Eigen::Matrix3d::Identity();
      if (angle > 0) rest = Eigen::AngleAxisd(angle, spec.rest_rotation / angle).toRotationMatrix();
      bone.rest = mirror * rest * mirror;
    } else if (top.parent > 0) {
      bone.origin = Eigen::Vector3d(0, m.spec.bones[top.parent].length_mm * s, 0);
    }
    bone.num_dofs = top.num_dofs;
    for (int j = 0; j < top.num_dofs; ++j) {
      bone.dof[j] = top.dof[j];
      bone.axis_index[j] = top.is_abduction[j] ? 2 : 0;
      // Right hand: flexion +x, abduction −z; the mirror keeps +x and turns −z into +z.
      bone.axis_sign[j] = top.is_abduction[j] ? (left ? 1.0 : -1.0) : 1.0;
    }
  }

  // Chains: the joint angles between each bone and the palm, palm side first.
  for (int b = 0; b < kHandNumBones; ++b) {
    std::array<int, kHandNumBones> path{};
    int n = 0;
    for (int c = b; c > 0; c = topology[c].parent) path[n++] = c;
    int size = 0;
    for (int k = n - 1; k >= 0; --k) {
      const HandBoneTopology& top = topology[path[k]];
      for (int j = 0; j < top.num_dofs; ++j) m.chain[b][size++] = top.dof[j];
    }
    m.chain_size[b] = size;
  }

  // Keypoints: the wrist, then per finger the bases of its three bones and the tip of the last.
  m.points[0] = {0, Eigen::Vector3d::Zero()};
  for (int f = 0; f < kHandNumFingers; ++f) {
    const int b = 1 + 3 * f;
    for (int k = 0; k < 3; ++k) m.points[1 + 4 * f + k] = {b + k, Eigen::Vector3d::Zero()};
    m.points[4 + 4 * f] = {b + 2, Eigen::Vector3d(0, m.bones[b + 2].length, 0)};
  }

  for (int g = 0; g < kHandNumGaussians; ++g) {
    const HandGaussianSpec& spec = m.spec.gaussians[g];
    const int b = findHandBone(spec.bone);
    m.points[kHandNumKeypoints + g] = {b, mirror * spec.offset_mm * s};
    HandGaussianInfo& info = m.gaussians[g];
    info.bone = static_cast<HandBone>(b);
    info.part = spec.part;
    info.fingertip = spec.fingertip;
    info.sigma_mm = spec.sigma_mm * s;
    info.dof_mask = 0;
    for (int k = 0; k < m.chain_size[b]; ++k) info.dof_mask |= std::uint32_t(1) << m.chain[b][k];
    if (spec.fingertip) m.fingertip_gaussian[topology[b].finger] = g;
  }
  return impl;
}

// ---- model ----

HandModel::HandModel() : impl_(Impl::build(HandModelSpec::defaults())) {}

HandModel::HandModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

Expected<HandModel> HandModel::create(const HandModelSpec& spec) {
  HOTRACK_RETURN_IF_ERROR(spec.validate());
  return HandModel(Impl::build(spec));
}

Expected<HandModel> HandModel::defaultModel(HandSide side, double scale) {
  return create(HandModelSpec::defaults(side, scale));
}

const HandModelSpec& HandModel::spec() const { return impl_->spec; }

HandPose HandModel::clamped(const HandPose& pose) const {
  HandPose out = pose;
  for (int i = 0; i < kHandNumAngles; ++i) {
    const HandAngleLimit& l = impl_->spec.limits[i];
    out.angles[i] = std::clamp(pose.angles[i], l.lower, l.upper);
  }
  return out;
}

bool HandModel::withinLimits(const HandPose& pose) const {
  for (int i = 0; i < kHandNumAngles; ++i) {
    const HandAngleLimit& l = impl_->spec.limits[i];
    if (!(pose.angles[i] >= l.lower && pose.angles[i] <= l.upper)) return false;
  }
  return true;
}

const HandGaussianInfo& HandModel::gaussian(int g) const {
  assert(g >= 0 && g < kHandNumGaussians);
  return impl_->gaussians[g];
}

int HandModel::fingertipGaussian(HandFinger finger) const {
  return impl_->fingertip_gaussian[static_cast<int>(finger)];
}

double HandModel::boneLength(HandBone bone) const {
  return impl_->bones[static_cast<int>(bone)].length;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

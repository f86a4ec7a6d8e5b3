// Forward kinematics of the hand and the analytic Jacobians of its points (§5: each Gaussian
// "rigidly rigged to one bone"; the optimiser of §6 needs ∂μ_i/∂X for every term of §7).
//
// One pass from the palm out computes every bone frame and, on the way, every joint's axis and
// centre in the camera frame. A point p on a bone then has, w.r.t. the increment δ of
// HandPose::applyIncrement at δ = 0, the Jacobian columns
//   translation δt:       I                      (p moves with t)
//   rotation δω:          −[p − t]×              (δω × (p − t), a turn about the wrist)
//   joint angle θ_j:      a_j × (p − c_j)        (revolute joint, axis a_j through c_j)
// for the joints on its bone's chain to the palm, and zero for all others.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "hotrack/hand_model.h"
#include "model/hand_model_impl.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

constexpr int kJacobianSize = 3 * kHandNumDofs;  // doubles per point, column-major 3×26

// frame ← frame · Rot(e_k, angle): a turn about the frame's own axis k mixes its two other
// columns only.
void turnAboutOwnAxis(Eigen::Matrix3d* frame, int k, double angle) {
  const int i = (k + 1) % 3;
  const int j = (k + 2) % 3;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const Eigen::Vector3d ci = frame->col(i);
  const Eigen::Vector3d cj = frame->col(j);
  frame->col(i) = c * ci + s * cj;
  frame->col(j) = c * cj - s * ci;
}

Status checkPose(const HandPose& pose) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(pose.translation[i]))
      return invalidArgument("hand pose translation[" + std::to_string(i) + "] is not finite");
  }
  if (!pose.rotation.allFinite()) return invalidArgument("hand pose rotation is not finite");
  for (int i = 0; i < kHandNumAngles; ++i) {
    if (!std::isfinite(pose.angles[i]))
      return invalidArgument("hand pose angles[" + std::to_string(i) + "] (" +
                             handDofName(kHandNumGlobalDofs + i) + ") is not finite");
  }
  // A non-rotation would silently scale or shear the hand and break the Jacobians.
  const double off = (pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity())
                         .cwiseAbs()
                         .maxCoeff();
  if (off > 1e-6 || pose.rotation.determinant() <= 0)
    return invalidArgument(
        "hand pose rotation is not a rotation matrix (max |RᵀR − I| = " + std::to_string(off) +
        ", det = " + std::to_string(pose.rotation.determinant()) + ")");
  return Status();
}

}  // namespace

HandPointJacobian HandKinematics::keypointJacobian(int k) const {
  assert(has_jacobians_ && k >= 0 && k < kHandNumKeypoints);
  return HandPointJacobian(jacobians_.data() + kJacobianSize * k);
}

HandPointJacobian HandKinematics::gaussianJacobian(int g) const {
  assert(has_jacobians_ && g >= 0 && g < kHandNumGaussians);
  return HandPointJacobian(jacobians_.data() + kJacobianSize * (kHandNumKeypoints + g));
}

Status HandModel::evaluate(const HandPose& pose, HandKinematics* out, bool with_jacobians) const {
  if (out == nullptr) return invalidArgument("HandModel::evaluate: out is null");
  HOTRACK_RETURN_IF_ERROR(checkPose(pose));
  const Impl& m = *impl_;

  // Bone frames, parents first; each joint's axis and centre in the camera frame.
  std::array<Eigen::Vector3d, kHandNumDofs> axis;
  std::array<Eigen::Vector3d, kHandNumDofs> centre;
  std::array<RigidPose, kHandNumBones>& frames = out->cam_from_bone;
  frames[0].rotation = pose.rotation;
  frames[0].translation = pose.translation;
  for (int b = 1; b < kHandNumBones; ++b) {
    const Impl::Bone& bone = m.bones[b];
    const RigidPose& parent = frames[bone.parent];
    const Eigen::Vector3d origin = parent.rotation * bone.origin + parent.translation;
    Eigen::Matrix3d frame = parent.rotation * bone.rest;
    for (int j = 0; j < bone.num_dofs; ++j) {
      const int dof = bone.dof[j];
      const int k = bone.axis_index[j];
      const double sign = bone.axis_sign[j];
      // The inner joint's axis is taken after the outer rotation (Rot(abduction)·Rot(flexion)).
      axis[dof] = sign * frame.col(k);
      centre[dof] = origin;
      turnAboutOwnAxis(&frame, k, sign * pose.angles[dof - kHandNumGlobalDofs]);
    }
    frames[b].rotation = frame;
    frames[b].translation = origin;
  }

  for (int p = 0; p < kHandNumPoints; ++p) {
    const Impl::Point& point = m.points[p];
    const RigidPose& frame = frames[point.bone];
    const Eigen::Vector3d position = frame.rotation * point.offset + frame.translation;
    if (p < kHandNumKeypoints) {
      out->keypoints[p] = position;
    } else {
      IsotropicGaussian& g = out->gaussians[p - kHandNumKeypoints];
      g.mean = position;
      g.sigma = m.gaussians[p - kHandNumKeypoints].sigma_mm;
      g.weight = 1.0;
    }
  }

  out->has_jacobians_ = with_jacobians;
  if (!with_jacobians) return Status();

  out->jacobians_.resize(std::size_t(kHandNumPoints) * kJacobianSize);  // once, then reused
  double* all = out->jacobians_.data();
  for (int p = 0; p < kHandNumPoints; ++p) {
    const Impl::Point& point = m.points[p];
    const Eigen::Vector3d& position =
        p < kHandNumKeypoints ? out->keypoints[p] : out->gaussians[p - kHandNumKeypoints].mean;
    double* jac = all + kJacobianSize * p;
    std::fill(jac, jac + kJacobianSize, 0.0);
    jac[0] = jac[4] = jac[8] = 1.0;  // ∂p/∂δt = I
    // ∂p/∂δω = −[d]×, d = p − t: column k is e_k × d.
    const Eigen::Vector3d d = position - pose.translation;
    jac[9 + 1] = -d.z();
    jac[9 + 2] = d.y();
    jac[12 + 0] = d.z();
    jac[12 + 2] = -d.x();
    jac[15 + 0] = -d.y();
    jac[15 + 1] = d.x();
    const auto& chain = m.chain[point.bone];
    for (int k = 0; k < m.chain_size[point.bone]; ++k) {
      const int dof = chain[k];
      const Eigen::Vector3d column = axis[dof].cross(position - centre[dof]);
      jac[3 * dof + 0] = column.x();
      jac[3 * dof + 1] = column.y();
      jac[3 * dof + 2] = column.z();
    }
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

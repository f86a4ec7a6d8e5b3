// HandPose: the 26-parameter increment of the optimiser and the vector form.
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "hotrack/hand_model.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

// exp([w]×) by Rodrigues' formula, R = I + A·K + B·K² with K = [w]×, A = sin θ / θ and
// B = (1 − cos θ) / θ². Below θ = 1e-4 the Taylor series (error < θ⁴/120 ≈ 1e-18) replaces
// the quotients, which lose all their digits as θ → 0.
Eigen::Matrix3d expRotation(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double a, b;
  if (theta < 1e-4) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  Eigen::Matrix3d k;
  k << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return Eigen::Matrix3d::Identity() + a * k + b * (k * k);
}

}  // namespace

Status HandPose::applyIncrement(const double* delta) {
  if (delta == nullptr) return invalidArgument("applyIncrement: delta is null");
  for (int i = 0; i < kHandNumDofs; ++i) {
    if (!std::isfinite(delta[i]))
      return invalidArgument("applyIncrement: delta[" + std::to_string(i) + "] (" + handDofName(i) +
                             ") is not finite");
  }
  translation += Eigen::Vector3d(delta[0], delta[1], delta[2]);
  // Left-multiplied: the increment is a rotation about camera axes through the wrist, so its
  // Jacobian column for a point p is δω × (p − t), with no singularity at any orientation.
  const Eigen::Matrix3d turned =
      expRotation(Eigen::Vector3d(delta[3], delta[4], delta[5])) * rotation;
  // Products of rotations drift from orthonormality by rounding; the nearest unit quaternion
  // puts the result back on SO(3) (pose invariant).
  rotation = Eigen::Quaterniond(turned).normalized().toRotationMatrix();
  for (int i = 0; i < kHandNumAngles; ++i) angles[i] += delta[kHandNumGlobalDofs + i];
  return Status();
}

std::array<double, kHandNumDofs> HandPose::toVector() const {
  std::array<double, kHandNumDofs> v{};
  const Eigen::AngleAxisd aa(rotation);
  const Eigen::Vector3d w = aa.axis() * aa.angle();
  for (int i = 0; i < 3; ++i) {
    v[i] = translation[i];
    v[3 + i] = w[i];
  }
  for (int i = 0; i < kHandNumAngles; ++i) v[kHandNumGlobalDofs + i] = angles[i];
  return v;
}

HandPose HandPose::fromVector(const std::array<double, kHandNumDofs>& v) {
  HandPose pose;
  pose.translation = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.rotation = expRotation(Eigen::Vector3d(v[3], v[4], v[5]));
  for (int i = 0; i < kHandNumAngles; ++i) pose.angles[i] = v[kHandNumGlobalDofs + i];
  return pose;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

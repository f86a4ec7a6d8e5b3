#include "hotrack/pose.h"

#include <algorithm>
#include <cmath>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

RigidPose RigidPose::fromQuaternion(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  RigidPose pose;
  pose.rotation = q.normalized().toRotationMatrix();
  pose.translation = t;
  return pose;
}

RigidPose RigidPose::fromAxisAngle(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& t) {
  RigidPose pose;
  const double angle = axis_angle.norm();
  if (angle > 0) pose.rotation = Eigen::AngleAxisd(angle, axis_angle / angle).toRotationMatrix();
  pose.translation = t;
  return pose;
}

Eigen::Vector3d RigidPose::axisAngle() const {
  const Eigen::AngleAxisd aa(rotation);
  return aa.axis() * aa.angle();
}

double rotationDistance(const RigidPose& a, const RigidPose& b) {
  // atan2 of sin and cos keeps full precision near 0 and π, where acos of the trace does not.
  const Eigen::Matrix3d r = a.rotation.transpose() * b.rotation;
  const Eigen::Vector3d sin_axis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  const double cos_angle = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::atan2(sin_axis.norm() / 2.0, cos_angle);
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

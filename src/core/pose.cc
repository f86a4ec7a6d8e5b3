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
  const Eigen::Matrix3d relative = a.rotation.transpose() * b.rotation;
  const double c = std::clamp((relative.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

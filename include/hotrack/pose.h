// hotrack/pose.h — rigid transforms between frames, named after the frames they map.
//
// A RigidPose `cam_from_object` maps a point in object coordinates to camera coordinates:
// p_cam = rotation · p_object + translation (millimetres). Invariant: rotation is orthonormal
// with determinant +1 (the constructors and composition keep it so).
//
// Storage is a 3×3 matrix and a 3-vector, not an Eigen quaternion, on purpose: these Eigen
// types have the same layout whatever SIMD flags a user compiles with, so the structs are
// ABI-stable across -mavx / -msse builds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hotrack/export.h"
#include "hotrack/version.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

struct HOTRACK_EXPORT RigidPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  static RigidPose identity() { return RigidPose(); }
  /// From a unit quaternion (normalised here) and a translation in mm.
  static RigidPose fromQuaternion(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);
  /// From an axis-angle vector (direction = axis, norm = angle in radians) and a translation.
  static RigidPose fromAxisAngle(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& t);

  Eigen::Quaterniond quaternion() const { return Eigen::Quaterniond(rotation); }
  /// The axis-angle vector of the rotation, angle in [0, π].
  Eigen::Vector3d axisAngle() const;

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  /// Composition: (a_from_b * b_from_c) is a_from_c.
  RigidPose operator*(const RigidPose& other) const {
    RigidPose r;
    r.rotation = rotation * other.rotation;
    r.translation = rotation * other.translation + translation;
    return r;
  }
  RigidPose inverse() const {
    RigidPose r;
    r.rotation = rotation.transpose();
    r.translation = -(r.rotation * translation);
    return r;
  }
};

/// The rotation angle between two poses' rotations, in radians, in [0, π].
HOTRACK_EXPORT double rotationDistance(const RigidPose& a, const RigidPose& b);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack

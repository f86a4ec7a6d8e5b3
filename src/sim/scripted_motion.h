// Smooth motion for the scripted sequences: key poses interpolated with a cosine ease (zero
// velocity at every key, as a hand pausing between movements), rotations by slerp, joint angles
// componentwise. Private to src/sim.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

#include "hotrack/hand_model.h"
#include "hotrack/pose.h"

namespace hotrack::internal {

/// 0 at u <= 0, 1 at u >= 1, (1 − cos πu)/2 between: C¹, peak slope π/2.
inline double cosineEase(double u) {
  if (u <= 0) return 0.0;
  if (u >= 1) return 1.0;
  return 0.5 - 0.5 * std::cos(3.14159265358979323846 * u);
}

/// A piecewise-eased track of values at key times (strictly increasing). Before the first key
/// the first value, after the last the last.
template <typename T, typename Lerp>
T evaluateTrack(const std::vector<double>& times, const std::vector<T>& values, double t,
                Lerp lerp) {
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  std::size_t k = 0;
  while (k + 1 < times.size() && times[k + 1] <= t) ++k;
  const double u = (t - times[k]) / (times[k + 1] - times[k]);
  return lerp(values[k], values[k + 1], cosineEase(u));
}

/// A rigid pose key: rotation as a quaternion (interpolated by slerp along the shorter arc).
struct PoseKey {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

inline PoseKey lerpPose(const PoseKey& a, const PoseKey& b, double e) {
  PoseKey r;
  r.rotation = a.rotation.slerp(e, b.rotation).normalized();
  r.translation = (1 - e) * a.translation + e * b.translation;
  return r;
}

inline RigidPose toRigid(const PoseKey& k) {
  RigidPose p;
  p.rotation = k.rotation.normalized().toRotationMatrix();
  p.translation = k.translation;
  return p;
}

inline PoseKey toKey(const RigidPose& p) {
  PoseKey k;
  k.rotation = Eigen::Quaterniond(p.rotation).normalized();
  k.translation = p.translation;
  return k;
}

using Angles = std::array<double, kHandNumAngles>;

inline Angles lerpAngles(const Angles& a, const Angles& b, double e) {
  Angles r;
  for (int i = 0; i < kHandNumAngles; ++i) r[i] = (1 - e) * a[i] + e * b[i];
  return r;
}

/// A scalar track (e.g. a grasp's closing parameter or an in-hand rotation angle).
inline double lerpScalar(const double& a, const double& b, double e) { return (1 - e) * a + e * b; }

}  // namespace hotrack::internal

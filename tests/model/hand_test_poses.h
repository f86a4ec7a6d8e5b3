// Random hand poses shared by the hand model tests.
#pragma once

#include <random>

#include <Eigen/Geometry>

#include "hotrack/hand_model.h"

namespace hotrack {

// A random rotation (uniform unit quaternion), translation in front of the camera and angles
// inside the limits.
inline HandPose randomPose(const HandModel& model, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> unit(0, 1);
  HandPose pose;
  pose.translation =
      Eigen::Vector3d(400 * unit(rng) - 200, 400 * unit(rng) - 200, 300 + 500 * unit(rng));
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  pose.rotation = q.normalized().toRotationMatrix();
  for (int i = 0; i < kHandNumAngles; ++i) {
    const HandAngleLimit& l = model.limit(i);
    pose.angles[i] = l.lower + (l.upper - l.lower) * unit(rng);
  }
  return pose;
}

}  // namespace hotrack

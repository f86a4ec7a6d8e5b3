// energy/posed_scene.h — the scene model at one pose, as the terms read it, and the gradient
// they write: per model Gaussian ∂E/∂μ plus direct ∂E/∂x for the parameter priors, chained
// into the 32 parameters once per evaluation (chain()).
#pragma once

#include <array>
#include <vector>

#include "energy/pair_kernels.h"
#include "hotrack/energy.h"

namespace hotrack::internal {

/// Float structure-of-arrays storage for up to `capacity` Gaussians, padded to 16.
struct GaussianBuffer {
  std::vector<float> x, y, z, sigma2, weight;
  std::vector<double> x_double, y_double, z_double;  // the means before rounding to float
  std::vector<std::uint8_t> label;
  int count = 0;
  int padded = 0;
  void resize(int n);  // sets count and padded; padding: weight 0, sigma2 1, mean 0
  GaussianArrays arrays() const;
};

/// The arrays of a data mixture (its padding already has weight 0).
GaussianArrays dataArrays(const DataMixture* mixture);

class PosedScene {
 public:
  /// Poses the models: hand kinematics (with Jacobians when with_jacobians), object Gaussians
  /// in the camera frame, both as float arrays with weights f_i. Allocates only when the
  /// object grows. Error: invalid inputs or pose.
  Status prepare(const EnergyInputs& inputs, const ScenePose& pose, bool with_jacobians);

  const EnergyInputs& inputs() const { return *inputs_; }
  const ScenePose& pose() const { return pose_; }
  const HandModel& handModel() const { return *inputs_->hand_model; }
  const HandKinematics& hand() const { return kinematics_; }
  bool withJacobians() const { return with_jacobians_; }
  bool hasObject() const { return object_count_ > 0; }
  int objectCount() const { return object_count_; }
  /// Object Gaussian centres in the camera frame (double), model order.
  const std::vector<Eigen::Vector3d>& objectMeans() const { return object_means_; }
  /// Hand (30) and object model Gaussians with weight f_i and labels (hand parts, kObject).
  const GaussianBuffer& handArrays() const { return hand_arrays_; }
  const GaussianBuffer& objectArrays() const { return object_arrays_; }
  GaussianArrays handData() const { return dataArrays(inputs_->hand_data); }
  GaussianArrays objectData() const { return dataArrays(inputs_->object_data); }

 private:
  const EnergyInputs* inputs_ = nullptr;
  ScenePose pose_;
  HandKinematics kinematics_;
  bool with_jacobians_ = false;
  int object_count_ = 0;
  std::vector<Eigen::Vector3d> object_means_;
  GaussianBuffer hand_arrays_;
  GaussianBuffer object_arrays_;
};

class SceneGradient {
 public:
  /// Zeroes the gradient for a scene with `object_count` object Gaussians.
  void reset(int object_count);
  /// ∂E/∂μ of hand Gaussian g (0–29) and of object Gaussian g, mm⁻¹-scaled; added to.
  double* handMean(int g) { return &hand_mean_[std::size_t(3 * g)]; }
  double* objectMean(int g) { return &object_mean_[std::size_t(3 * g)]; }
  /// Direct ∂E/∂δ of the 32 parameters (the priors); added to.
  double* params() { return params_.data(); }
  /// ∂E/∂δ = direct + Σ_g J_gᵀ ∂E/∂μ_g, into out (32 values). Needs scene.withJacobians().
  void chain(const PosedScene& scene, double* out) const;

 private:
  std::array<double, 3 * kHandNumGaussians> hand_mean_{};
  std::vector<double> object_mean_;
  std::array<double, kSceneNumParams> params_{};
  int object_count_ = 0;
};

}  // namespace hotrack::internal

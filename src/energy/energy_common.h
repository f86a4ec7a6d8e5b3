// energy/energy_common.h — small helpers shared by the energy terms.
#pragma once

#include <Eigen/Core>

namespace hotrack::internal {

/// [v]×, the cross-product matrix.
Eigen::Matrix3d skewMatrix(const Eigen::Vector3d& v);

/// log of a rotation: its axis-angle vector, angle in [0, π].
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& rotation);

/// J_l⁻¹(φ), the inverse left Jacobian of SO(3): log(exp([δ]×) exp([φ]×)) ≈ φ + J_l⁻¹(φ) δ.
Eigen::Matrix3d inverseLeftJacobian(const Eigen::Vector3d& phi);

}  // namespace hotrack::internal

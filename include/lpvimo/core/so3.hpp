// SO(3) helpers: hat/vee, exponential and logarithm maps, left/right Jacobians.
// Conventions (docs/conventions.md): rotation vectors in radians, right perturbation
// R ⊞ δθ = R·Exp(δθ). Formulas: Barfoot, "State Estimation for Robotics" (2017), §7.1;
// Forster et al., T-RO 2017, eqs. (1)-(8).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lpvimo {

/// Skew-symmetric matrix [v]× such that [v]×·w = v × w.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// Inverse of skew(): the vector of a skew-symmetric matrix (its symmetric part is ignored).
Eigen::Vector3d vee(const Eigen::Matrix3d& m);

/// Exp: rotation vector φ [rad] → rotation matrix (Rodrigues), exact near φ = 0.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi);

/// Exp as a unit quaternion (Hamilton).
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& phi);

/// Log: rotation matrix → rotation vector φ with |φ| ≤ π. Stable near 0 and near π
/// (computed through the quaternion, whose sign is fixed to w ≥ 0).
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);

/// Log of a unit quaternion; q and −q give the same result.
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q);

/// Right Jacobian J_r(φ): Exp(φ + δ) ≈ Exp(φ)·Exp(J_r(φ)·δ).
Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& phi);

/// Inverse of the right Jacobian: Log(Exp(φ)·Exp(δ)) ≈ φ + J_r⁻¹(φ)·δ.
Eigen::Matrix3d so3_right_jacobian_inv(const Eigen::Vector3d& phi);

/// Left Jacobian J_l(φ) = J_r(−φ): Exp(φ + δ) ≈ Exp(J_l(φ)·δ)·Exp(φ).
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi);

/// Inverse of the left Jacobian.
Eigen::Matrix3d so3_left_jacobian_inv(const Eigen::Vector3d& phi);

/// Nearest rotation matrix (SVD projection) of an almost-orthonormal matrix.
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& m);

/// Rotation R = Rz(yaw)·Ry(pitch)·Rx(roll) [rad].
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

/// Yaw [rad] of R in (−π, π]: the heading of the body x axis projected onto the world xy plane.
double yaw_of(const Eigen::Matrix3d& R);

/// Wrap an angle [rad] to (−π, π].
double wrap_angle(double angle);

}  // namespace lpvimo

// SE(3) as a unit quaternion and a translation, with exp/log on the tangent [ρ, φ]
// (translation first, then rotation: the order used everywhere in lpvimo).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lpvimo {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Rigid transform T_a_b: maps points from frame b into frame a, p_a = R_a_b·p_b + t_a_b.
class SE3 {
 public:
  SE3() = default;
  SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);
  SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

  /// From a 4×4 homogeneous matrix (its rotation block is re-orthonormalized).
  static SE3 from_matrix(const Eigen::Matrix4d& m);
  static SE3 identity() { return SE3(); }

  /// exp([ρ, φ]) = [Exp(φ), J_l(φ)·ρ].
  static SE3 exp(const Vector6d& xi);
  /// Inverse of exp(): [ρ, φ] with |φ| ≤ π.
  Vector6d log() const;

  const Eigen::Quaterniond& quaternion() const { return q_; }
  Eigen::Matrix3d rotation() const { return q_.toRotationMatrix(); }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Matrix4d matrix() const;
  /// True when the translation and the quaternion's coefficients are finite.
  bool all_finite() const { return t_.allFinite() && q_.coeffs().allFinite(); }

  SE3 inverse() const;
  SE3 operator*(const SE3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

  /// Adjoint Ad(T) in the [ρ, φ] order: T·exp(ξ)·T⁻¹ = exp(Ad(T)·ξ).
  Matrix6d adjoint() const;

 private:
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_ = Eigen::Vector3d::Zero();
};

}  // namespace lpvimo

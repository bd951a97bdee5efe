// The navigation state of the body (IMU) frame b in the world frame w.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/time.hpp"

namespace lpvimo {

using Vector15d = Eigen::Matrix<double, 15, 1>;

/// Pose, velocity and IMU biases at time t_ns. Tangent order (docs/conventions.md):
/// [δp (3), δθ (3), δv (3), δb_a (3), δb_g (3)], rotation perturbed on the right.
struct NavState {
  TimeNs t_ns = 0;                                            ///< stamp [ns], IMU clock
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();  ///< orientation R_w_b
  Eigen::Vector3d p_w_b = Eigen::Vector3d::Zero();            ///< position of b in w [m]
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();              ///< velocity of b in w [m/s]
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();              ///< accelerometer bias [m/s²]
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();              ///< gyroscope bias [rad/s]

  Eigen::Matrix3d R_w_b() const { return q_w_b.toRotationMatrix(); }
  SE3 T_w_b() const { return SE3(q_w_b, p_w_b); }

  /// state ⊞ δ with δ in the tangent order above.
  NavState boxplus(const Vector15d& delta) const;
  /// a ⊟ b: the δ such that b ⊞ δ = a (same tangent order).
  static Vector15d boxminus(const NavState& a, const NavState& b);

  /// True when every component is finite and the quaternion has unit norm (±1e-6).
  bool is_valid() const;
};

}  // namespace lpvimo

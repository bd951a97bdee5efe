// From a LiDAR registration (pose of the LiDAR frame l in the map/world frame, with a 6×6
// information in l's [δp, δθ] tangent) to a measurement of the body pose.
//
// With T_w_b = T_w_l·T_l_b and the right perturbation of docs/conventions.md on both poses:
//   R_w_b·Exp(δθ_b) = R_w_l·Exp(δθ_l)·R_l_b  ⇒  δθ_l = R_l_b·δθ_b,
//   p_w_b + δp_b = p_w_l + δp_l + R_w_l·Exp(δθ_l)·p_l_b  ⇒  δp_l = δp_b + R_w_l·[p_l_b]×·δθ_l,
// so δ_l = A·δ_b with A = [[I, R_w_l·[p_l_b]×·R_l_b], [0, R_l_b]] and the body information is
// Λ_b = Aᵀ·Λ_l·A (first order; exact for the linearized Gaussian).
#pragma once

#include "lpvimo/core/se3.hpp"

namespace lpvimo {

struct BodyPoseMeasurement {
  SE3 T_w_b;
  Matrix6d information = Matrix6d::Zero();  ///< [δp_b, δθ_b]
};

/// Converts T_w_l with `information_l` into a body-pose measurement through the extrinsic T_b_l.
BodyPoseMeasurement body_pose_from_lidar(const SE3& T_w_l, const Matrix6d& information_l,
                                         const SE3& T_b_l);

/// The Jacobian A = ∂δ_l/∂δ_b above.
Matrix6d lidar_from_body_tangent(const SE3& T_w_l, const SE3& T_b_l);

}  // namespace lpvimo

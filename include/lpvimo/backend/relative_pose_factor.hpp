// Relative-pose (odometry) factor between two pose blocks i, j: the measured motion
// ΔT = (ΔR, Δp) = T_iᵀ·T_j from the sliding window, as a constraint of the global pose graph
// (backend/pose_graph.hpp). Residual, [translation, rotation] order, weighted per axis:
//   r_p = R_iᵀ(p_j − p_i) − Δp,   r_θ = Log(ΔRᵀ·R_iᵀ·R_j),   r = W·[r_p; r_θ].
// Derivation with the PoseManifold perturbations p ← p + δp, R ← R·Exp(δθ), d = p_j − p_i:
//   ∂r_p/∂δp_i = −R_iᵀ,  ∂r_p/∂δp_j = R_iᵀ,
//   ∂r_p/∂δθ_i = [R_iᵀd]×      (Exp(−δθ)·R_iᵀd ≈ R_iᵀd − δθ×R_iᵀd = R_iᵀd + [R_iᵀd]×δθ),
//   ∂r_p/∂δθ_j = 0,
//   ∂r_θ/∂δθ_j = J_r⁻¹(r_θ)    (E·Exp(δθ_j), E = ΔRᵀR_iᵀR_j),
//   ∂r_θ/∂δθ_i = −J_r⁻¹(r_θ)·R_jᵀR_i
//                (ΔRᵀ·Exp(−δθ_i)·R_iᵀR_j = E·Exp(−R_jᵀR_i·δθ_i) by the adjoint),
//   ∂r_θ/∂δp = 0.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "lpvimo/core/se3.hpp"

namespace ceres {
class CostFunction;
}

namespace lpvimo {

/// 6 residuals on two PoseManifold blocks (7 doubles each). `sigma_p` [m] and `sigma_theta`
/// [rad] per axis; InputError unless both are positive and finite.
std::shared_ptr<ceres::CostFunction> make_relative_pose_factor(const SE3& T_i_j, double sigma_p,
                                                               double sigma_theta);

}  // namespace lpvimo

// The IMU factor between keyframe states i and j, built from an ImuPreintegration.
//
// Parameter blocks (8, so other factors can share any of them):
//   pose_i (7, PoseManifold), v_i (3), b_a,i (3), b_g,i (3), pose_j (7), v_j (3), b_a,j (3), b_g,j
//   (3)
// Residual (15, order of docs/conventions.md), with δb = b_i − b̄ (b̄ the linearisation point),
// corrected deltas ΔR̃ = ΔR·Exp(J_R,g·δb_g), Δṽ = Δv + J_v,a·δb_a + J_v,g·δb_g, Δp̃ likewise,
// T = t_j − t_i and g_w = (0, 0, −g):
//   r_Δp = R_iᵀ·(p_j − p_i − v_i·T − ½·g_w·T²) − Δp̃
//   r_ΔR = Log(ΔR̃ᵀ·R_iᵀ·R_j)
//   r_Δv = R_iᵀ·(v_j − v_i − g_w·T) − Δṽ
//   r_b_a = b_a,j − b_a,i
//   r_b_g = b_g,j − b_g,i
// whitened as L·r with LᵀL = Σ⁻¹, Σ = ImuPreintegration::covariance(). Eigenvalues of Σ below
// params.min_variance are raised to it (zero or ill-conditioned covariance never yields NaN/Inf);
// T ≤ 0 or T > params.max_interval_s, or a non-finite Σ, throw InputError at construction.
#pragma once

#include <Eigen/Core>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/imu/preintegration.hpp"

namespace ceres {
class CostFunction;
}

namespace lpvimo {

/// Unwhitened residual at two states (their biases are used; order as above).
Vector15d imu_residual(const ImuPreintegration& pim, const NavState& state_i,
                       const NavState& state_j);

/// Square-root information L (upper triangular not required: LᵀL = Σ⁻¹) with the eigenvalue
/// floor described above. Throws InputError for a non-finite covariance.
Matrix15d imu_sqrt_information(const ImuPreintegration& pim);

/// A new ceres::CostFunction (caller or ceres::Problem takes ownership) for the blocks above.
/// Throws InputError for an empty, too long or non-finite preintegration.
ceres::CostFunction* create_imu_factor(const ImuPreintegration& pim);

}  // namespace lpvimo

// First-order covariance of a state predicted from state i through a preintegration:
// x_t = predict(x_i, Δ), P_t = F·P_i·Fᵀ + Σ_t. With the right perturbation and the tangent
// [δp, δθ, δv, δb_a, δb_g] (T = t − t_i, Δ̃ the bias-corrected deltas, J the bias Jacobians):
//   δp_t = δp_i − R_i[Δp̃]×δθ_i + T·δv_i + R_i(J_p,a·δb_a + J_p,g·δb_g) + R_i·ε_p
//   δθ_t = ΔR̃ᵀ·δθ_i + J_R,g·δb_g + ε_θ
//   δv_t = δv_i − R_i[Δṽ]×δθ_i + R_i(J_v,a·δb_a + J_v,g·δb_g) + R_i·ε_v
//   δb_t = δb_i + ε_b
// where ε = [ε_p, ε_θ, ε_v, ε_b] is the preintegration noise with covariance Σ (rotated into w
// for the p and v rows).
#pragma once

#include <Eigen/Core>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/imu/preintegration.hpp"

namespace lpvimo {

/// F = ∂x_t/∂x_i (15×15) for state_i and the preintegration from it.
Matrix15d prediction_jacobian(const NavState& state_i, const ImuPreintegration& pim);

/// P_t = F·P_i·Fᵀ + G·Σ·Gᵀ with G rotating the p and v noise into the world frame.
Matrix15d propagate_covariance(const NavState& state_i, const Matrix15d& P_i,
                               const ImuPreintegration& pim);

}  // namespace lpvimo

// Magnetometer heading factor on a pose block (docs/factors.md §4). With B_b the calibrated
// field in the body frame and α_ref the azimuth of the Earth field in ENU,
//   r = wrap(α(R_w_b·B_b) − α_ref) / σ_ψ,   α(v) = atan2(v_y, v_x).
// The full attitude rotates the measured vector into the world, so the residual is tilt
// compensated and independent of the body axes. Right perturbation R·Exp(δθ):
//   B_w(δθ) ≈ B_w − R_w_b·[B_b]×·δθ,   ∂α/∂B_w = (−B_y, B_x, 0) / (B_x² + B_y²),
//   ∂r/∂δθ = −(1/σ_ψ)·∂α/∂B_w·R_w_b·[B_b]×,   ∂r/∂δp = 0.
// A pure yaw change δψ about world z moves r by exactly δψ/σ_ψ.
#pragma once

#include <Eigen/Core>
#include <memory>

namespace ceres {
class CostFunction;
}

namespace lpvimo {

/// 1 residual on a PoseManifold block (7 doubles). Throws InputError when σ_ψ ≤ 0 or B_b has no
/// length.
std::shared_ptr<ceres::CostFunction> make_heading_factor(const Eigen::Vector3d& B_b_uT,
                                                         double reference_azimuth_rad,
                                                         double sigma_rad);

/// σ_ψ [rad] of one gated reading: the configured σ₀ and the heading error a local disturbance
/// ΔB can cause. The gates see two components of ΔB: along the field (the norm deviation δF) and
/// across it in the vertical plane (F·δI, δI the dip deviation). The third, horizontal and across
/// the field, turns the heading by ≈ ΔB₃/(F cos I) and is not observed; for a disturbance of no
/// preferred direction its expected square is the mean of the other two:
///   σ_ψ² = σ₀² + κ²·(δF² + (F·δI)²) / (2·(F cos I)²).
/// κ = disturbance_inflation (0: σ₀ alone). Throws InputError for σ₀ ≤ 0, κ < 0 or a vertical
/// field.
double disturbed_heading_sigma(double sigma0_rad, double norm_deviation_uT,
                               double dip_deviation_rad, double field_norm_uT,
                               double inclination_rad, double disturbance_inflation);

}  // namespace lpvimo

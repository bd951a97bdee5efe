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

}  // namespace lpvimo

// Non-holonomic constraint of a wheeled vehicle (docs/factors.md §12): a wheel that rolls
// without slipping moves along its heading, so the vehicle's reference point (the middle of
// the rear axle of a car, the axle of a differential-drive robot) has no velocity sideways
// or up in the vehicle frame v (x forward, y left, z up). With the vehicle frame mounted at
// (R_b_v, p_b_v) in the body (IMU) frame, the reference point's velocity in v is
//   u_v = R_b_vᵀ·(R_w_bᵀ·v_w + ω × p_b_v),   ω = ω_meas − b_g,
// and the residual is its lateral and vertical part,
//   r = (e_yᵀ·u_v / σ_lat, e_zᵀ·u_v / σ_vert).
// Jacobians (rotation perturbed on the right, R ⊞ δθ = R·Exp(δθ), so Rᵀ ⊞ δθ ≈ (I − [δθ]×)·Rᵀ):
//   ∂(R_w_bᵀ·v_w)/∂δθ = [R_w_bᵀ·v_w]×,   ∂/∂v_w = R_w_bᵀ,   ∂/∂δp = 0,
//   ∂(ω × p_b_v)/∂b_g = ∂(−[p_b_v]×·(ω_meas − b_g))/∂b_g = [p_b_v]×,
// each premultiplied by diag(1/σ_lat, 1/σ_vert)·[e_y, e_z]ᵀ·R_b_vᵀ.
// It is a model, not a measurement: wheels slip in fast turns and on loose ground, which σ and
// the robust loss must cover (the constraint is off unless configured).
#pragma once

#include <Eigen/Core>
#include <memory>

namespace ceres {
class CostFunction;
}

namespace lpvimo {

class ConfigReader;

/// Section `non_holonomic` of the estimator config (docs/configuration.md).
struct NonHolonomicConfig {
  bool enabled = false;  ///< one constraint per window state after the first (or a restart)
  double lateral_sigma_mps = 0.05;   ///< σ of the sideways velocity [m/s]
  double vertical_sigma_mps = 0.05;  ///< σ of the upward velocity [m/s]
  /// Huber scale on the whitened residual [σ]: a slipping turn is down-weighted, not fused.
  double huber_scale = 2.0;
  /// Vehicle frame in the body frame: roll, pitch, yaw [deg] of R_b_v (v: x forward, y left,
  /// z up) and the reference point p_b_v [m].
  Eigen::Vector3d vehicle_rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference_point_m = Eigen::Vector3d::Zero();

  /// R_b_v from vehicle_rpy_deg.
  Eigen::Matrix3d R_b_v() const;
  /// Reads the keys above (all optional); ConfigError for values out of range.
  static NonHolonomicConfig load(const ConfigReader& section);
  /// The same checks for a config built in code.
  void validate() const;
};

/// 2 residuals on (pose: 7 doubles, PoseManifold; v_w: 3; b_g: 3). `omega_meas_radps` is the raw
/// gyro rate at the state's stamp (bias-corrected inside with b_g). Throws InputError for a
/// non-finite rate or frame, or σ ≤ 0.
std::shared_ptr<ceres::CostFunction> make_non_holonomic_factor(
    const Eigen::Matrix3d& R_b_v, const Eigen::Vector3d& p_b_v_m,
    const Eigen::Vector3d& omega_meas_radps, double lateral_sigma_mps, double vertical_sigma_mps);

}  // namespace lpvimo

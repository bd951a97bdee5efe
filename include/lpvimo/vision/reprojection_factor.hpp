// Inverse-depth reprojection factor (docs/vision.md §"Reprojection factor"): a landmark first
// seen by the camera at body pose i (its anchor) and observed again at body pose j.
//
// Parameters: T_w_bi, T_w_bj (PoseManifold blocks, 7 doubles each) and ρ, the landmark's
// inverse depth [1/m] along the anchor observation's ray x̄_i = (x_i, y_i, 1) (undistorted
// normalized coordinates). With the fixed camera extrinsic T_b_c = (R_bc, p_bc) (in the
// two-extrinsic form below, the anchor's in the first two lines, the observer's in the fourth):
//   P_ci = x̄_i / ρ                       anchor camera frame
//   P_bi = R_bc·P_ci + p_bc               anchor body frame
//   P_w  = R_i·P_bi + p_i                 world
//   P_bj = R_jᵀ·(P_w − p_j)               observing body frame
//   P_cj = R_bcᵀ·(P_bj − p_bc) = (X, Y, Z) observing camera frame
//   r    = W·(X/Z − x_j, Y/Z − y_j)       W: 2×2 square-root information on the normalized plane
// W = diag(f_x, f_y)/σ_px makes r the reprojection error in units of the pixel σ.
//
// Jacobians with the PoseManifold perturbations p ← p + δp, R ← R·Exp(δθ):
//   ∂r/∂P_cj = W·Jπ,  Jπ = [1/Z, 0, −X/Z²; 0, 1/Z, −Y/Z²]
//   ∂P_cj/∂P_bj = R_bcᵀ
//   ∂P_bj/∂δp_j = −R_jᵀ,   ∂P_bj/∂δθ_j = [P_bj]×   (Exp(−δθ)·P_bj ≈ P_bj + [P_bj]×·δθ)
//   ∂P_bj/∂P_w  = R_jᵀ
//   ∂P_w/∂δp_i  = I
//   ∂P_w/∂δθ_i  = −R_i·[P_bi]×   (R_i·Exp(δθ)·P_bi ≈ R_i·P_bi − R_i·[P_bi]×·δθ)
//   ∂P_w/∂ρ     = −R_i·R_bc·x̄_i/ρ²
// A landmark at ρ → 0 (far away) stays well defined: P_cj/‖P_cj‖ tends to the rotated ray, and
// the pose-i translation's influence vanishes with ρ, as it should.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "lpvimo/core/se3.hpp"

namespace ceres {
class CostFunction;
}

namespace lpvimo {

/// One observation pair of a landmark: the anchor ray and the observation at j, both
/// undistorted normalized coordinates (PinholeRadtanCamera::undistort).
struct ReprojectionObservation {
  Eigen::Vector2d xy_anchor = Eigen::Vector2d::Zero();
  Eigen::Vector2d xy_observed = Eigen::Vector2d::Zero();
};

/// Square-root information of a normalized-plane observation whose pixel error has σ `sigma_px`
/// on a camera of focal lengths `fx_px`, `fy_px`: diag(fx, fy)/σ. InputError unless all three
/// are positive and finite.
Eigen::Matrix2d reprojection_sqrt_information(double fx_px, double fy_px, double sigma_px);

/// 2 residuals on (T_w_bi, T_w_bj, ρ). The evaluation fails (returns false: Ceres rejects the
/// step) where the landmark is not in front of camera j (Z ≤ 1e-6 of its distance) or where
/// ρ ≤ 0. InputError for non-finite observations, extrinsic or weights.
std::shared_ptr<ceres::CostFunction> make_reprojection_factor(const ReprojectionObservation& obs,
                                                              const SE3& T_b_c,
                                                              const Eigen::Matrix2d& sqrt_info);

/// The same with a camera pose of its own in each body frame: T_bi_ci at the anchor, T_bj_cj at
/// the observation (R_bc, p_bc of the chain above taken from each). An observation made at a
/// stamp near but not at its window state's uses T_b_bframe·T_b_c, the body's motion from the
/// state to the frame (IMU-predicted) folded into the extrinsic.
std::shared_ptr<ceres::CostFunction> make_reprojection_factor(const ReprojectionObservation& obs,
                                                              const SE3& T_bi_ci,
                                                              const SE3& T_bj_cj,
                                                              const Eigen::Matrix2d& sqrt_info);

/// The same model as the factor for one landmark, without Ceres: the camera-j point
/// (P_cj above) of a landmark at inverse depth ρ along the anchor ray `xy_anchor`.
Eigen::Vector3d landmark_in_observing_camera(const Eigen::Vector2d& xy_anchor, double inverse_depth,
                                             const SE3& T_w_bi, const SE3& T_w_bj,
                                             const SE3& T_b_c);

}  // namespace lpvimo

// Optical-flow measurement models with their Jacobians (derivation in docs/factors.md §5–6).
// Symbols: R = R_w_b, v = v_w, ω = ω_meas − b_g (bias-corrected body rate), T_b_f = (R_b_f, p_b_f)
// the flow sensor's extrinsic, k the flow scale (1 = nominal).
//   velocity of the sensor in b:  v_b,f = Rᵀv + ω × p_b_f
//   module output (velocity mode): z = k·P·R_b_fᵀ·v_b,f,   P = first two rows
//   raw angular flow in the axes u (z_u opposite to the view direction, as the Crazyflie's
//   calib.yaml): v_u = R_b_uᵀ·v_b,f, ω_u = R_b_uᵀ·ω,
//     z = k·(v_u,x/d − ω_u,y,  v_u,y/d + ω_u,x),   d = distance to the ground along the view axis.
// The scale multiplies the whole flow: it models the pixel-angle calibration of the sensor, which
// scales the translational and rotational parts alike.
#pragma once

#include <Eigen/Core>

#include "lpvimo/core/se3.hpp"

namespace lpvimo {

/// Where the flow sensor looks in its own frame: along −z_f (Crazyflie: f = b, z up) or +z_f
/// (the simulator's convention: z_f is the view direction).
enum class FlowViewAxis { kMinusZ, kPlusZ };

/// The flow sensor's mounting: R_b_u (axes of the angular model), R_b_f, p_b_f.
struct FlowMount {
  Eigen::Matrix3d R_b_f = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_b_u = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_b_f = Eigen::Vector3d::Zero();  ///< lever arm [m]
  /// From the extrinsic and the view axis.
  static FlowMount from(const SE3& T_b_f, FlowViewAxis view);
  /// Unit view direction in b (towards the ground).
  Eigen::Vector3d view_b() const { return -R_b_u.col(2); }
};

/// A 2-vector prediction and its Jacobians on the tangent of each block
/// (pose [δp, δθ], v_w, b_g, scale).
struct FlowPrediction {
  Eigen::Vector2d z = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 6> d_pose = Eigen::Matrix<double, 2, 6>::Zero();
  Eigen::Matrix<double, 2, 3> d_v = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Matrix<double, 2, 3> d_bg = Eigen::Matrix<double, 2, 3>::Zero();
  Eigen::Vector2d d_scale = Eigen::Vector2d::Zero();
};

/// Module velocity (x, y in f) [m/s].
FlowPrediction predict_flow_velocity(const FlowMount& mount, const Eigen::Matrix3d& R_w_b,
                                     const Eigen::Vector3d& v_w, const Eigen::Vector3d& omega_meas,
                                     const Eigen::Vector3d& b_g, double scale);

/// Distance to the ground plane z = ground_z along the view axis from the state:
/// d = (p_z + ẑᵀR·p_b_f − ground_z) / (ẑᵀR·R_b_u·ẑ), with its tangent Jacobian on the pose.
/// Returns false when the view axis does not point down (no ground intersection).
bool distance_to_ground(const FlowMount& mount, const Eigen::Vector3d& p_w_b,
                        const Eigen::Matrix3d& R_w_b, double ground_z, double& d_m,
                        Eigen::Matrix<double, 1, 6>* d_pose = nullptr);

/// Raw angular flow (x, y) [rad/s] at distance d_m. `d_pose_of_d` (optional) is ∂d/∂pose when d
/// comes from the state; it is chained into d_pose.
FlowPrediction predict_angular_flow(const FlowMount& mount, const Eigen::Matrix3d& R_w_b,
                                    const Eigen::Vector3d& v_w, const Eigen::Vector3d& omega_meas,
                                    const Eigen::Vector3d& b_g, double d_m, double scale,
                                    const Eigen::Matrix<double, 1, 6>* d_pose_of_d = nullptr);

}  // namespace lpvimo

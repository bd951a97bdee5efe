// Optical-flow factors on (pose, v_w, b_g[, flow scale]) (docs/factors.md §5–6):
//   r = (z_meas − z_pred(x)) / σ,  z_pred from flow_model.hpp.
// Parameter blocks, in order: pose (7, PoseManifold), v_w (3), b_g (3) and, when `with_scale`,
// the flow scale k (1 double). The gyro rate ω_meas is the raw IMU reading nearest the flow stamp
// (bias-corrected inside with b_g).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "lpvimo/aiding/flow_model.hpp"

namespace ceres {
class CostFunction;
}

namespace lpvimo {

/// Velocity-mode module output (v_x, v_y in f) [m/s] with noise σ [m/s] per axis.
std::shared_ptr<ceres::CostFunction> make_flow_velocity_factor(const FlowMount& mount,
                                                               const Eigen::Vector2d& v_f_mps,
                                                               const Eigen::Vector3d& omega_meas,
                                                               double sigma_mps, bool with_scale);

/// How the angular factor gets the distance d along the view axis.
struct FlowDistance {
  bool from_state = false;  ///< true: d from the pose and ground_z; false: the measured d_m
  double d_m = 1.0;         ///< measured distance (range sensor, tilt corrected) [m]
  double ground_z = 0.0;    ///< world z of the ground plane under the sensor [m]
};

/// Raw angular flow (flow_x, flow_y) [rad/s] with noise σ [rad/s] per axis.
std::shared_ptr<ceres::CostFunction> make_angular_flow_factor(
    const FlowMount& mount, const Eigen::Vector2d& flow_radps, const Eigen::Vector3d& omega_meas,
    double sigma_radps, const FlowDistance& distance, bool with_scale);

/// Random walk of the flow scale between consecutive blocks: r = (k_j − k_i)/(σ_rw·√Δt), with
/// σ_rw [1/√s]. Blocks: k_i (1), k_j (1).
std::shared_ptr<ceres::CostFunction> make_flow_scale_random_walk_factor(double sigma_per_sqrt_s,
                                                                        double dt_s);

/// Prior on one scale block: r = (k − k̄)/σ. Block: k (1).
std::shared_ptr<ceres::CostFunction> make_flow_scale_prior_factor(double k_prior, double sigma);

}  // namespace lpvimo

// Simulated optical-flow ranging module looking down (sensor z axis = view direction):
//   velocity mode:  v_f = R_b_fᵀ·(R_w_bᵀ·v_w + ω_b × t_b_f), reported (v_x, v_y) and the height
//                   d = distance to the ground along z_f (ray cast), noise σ ∝ d;
//   angular mode:   flow_x = v_x/d − ω_y,  flow_y = v_y/d + ω_x  (v, ω in the axes
//                   u = (x_f, −y_f, −z_f), z up), as the
//                   Crazyflie PMW3901 (data/util calib.yaml), with the height as a range sample.
// Quality (0–255) falls with poor ground texture and large height; below min_quality the module
// reports nothing (a dropout, counted).
#pragma once

#include <optional>
#include <random>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/io/dataset.hpp"
#include "lpvimo/sim/trajectory.hpp"
#include "lpvimo/sim/world.hpp"

namespace lpvimo {

struct FlowSimConfig {
  double rate_hz = 50.0;              ///< [Hz]
  bool angular = false;               ///< raw angular flow instead of velocity + height
  double velocity_noise_mps = 0.02;   ///< velocity noise std per metre of height [m/s per m]
  double height_noise_m = 0.01;       ///< height noise std per metre of height [m per m]
  double angular_noise_radps = 0.05;  ///< angular-flow noise std [rad/s] (angular mode)
  double range_noise_m = 0.01;        ///< angular mode: the separate range sensor's noise std [m]
  double max_height_m = 4.0;          ///< beyond: no measurement [m]
  int min_quality = 60;               ///< dropouts below this quality
};

/// The ideal sensor-frame velocity of the module [m/s] (the definition the test checks).
Eigen::Vector3d flow_sensor_velocity(const Kinematics& k, const SE3& T_b_f);

/// One reading at IMU-clock time t_ns (stamped t_ns); nullopt = dropout (quality too low or no
/// ground in range). `t_s` is the scene time for the moving objects. `height_m`: the true
/// distance to the ground along the view axis; `range_m` (angular mode): the separate range
/// sensor's reading of it, with range_noise_m.
std::optional<FlowSample> simulate_flow(const FlowSimConfig& config, const World& world,
                                        const Kinematics& k, const SE3& T_b_f, TimeNs t_ns,
                                        double t_s, std::mt19937_64& rng,
                                        double* height_m = nullptr, double* range_m = nullptr);

}  // namespace lpvimo

// Static initialisation from a window of IMU samples at rest: gravity direction in b (whatever
// the mounting), gyroscope bias, and a roll/pitch-only orientation (yaw 0, left to the heading
// sources). Works with a 6-axis IMU. A non-static window is detected and reported, not used.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {

/// Thresholds of the static test. Motion is judged on the means of consecutive blocks of
/// `block_s`, not on raw sample spread: propellers or engines at idle make the raw specific
/// force vibrate by ~1 m/s² (EuRoC's start) while the body is at rest, and vibration averages
/// out over a block whereas motion does not.
struct StaticInitParams {
  double gravity_mps2 = 9.81;              ///< expected |g| [m/s²]
  double min_duration_s = 0.5;             ///< shortest usable window [s]
  double block_s = 0.25;                   ///< block length for the motion test [s]
  double max_acc_deviation_mps2 = 0.25;    ///< largest |block mean − mean| of acc [m/s²]
  double max_gyro_deviation_radps = 0.03;  ///< largest |block mean − mean| of gyro [rad/s]
  double max_gravity_error_mps2 = 0.3;     ///< largest | |mean acc| − g | [m/s²]

  /// Keys: the member names above.
  static StaticInitParams load(const ConfigReader& cfg);
};

/// Outcome of static_initialize(): the estimate and the statistics it rests on.
struct StaticInitResult {
  bool is_static = false;  ///< all checks passed
  std::string report;      ///< one line per check: value, threshold, pass/fail
  Eigen::Vector3d up_b = Eigen::Vector3d::UnitZ();      ///< unit "up" (−gravity) direction in b
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  ///< mean angular rate [rad/s]
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();  ///< R_w_b with R_w_b·up_b = z, yaw 0
  Eigen::Vector3d acc_mean_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_std_mps2 = Eigen::Vector3d::Zero();    ///< raw per-axis std (vibration)
  Eigen::Vector3d gyro_std_radps = Eigen::Vector3d::Zero();  ///< raw per-axis std
  /// Standard error of gyro_bias per axis, gyro_std/√n (white-noise assumption: periodic
  /// vibration averages out faster than this, so it is an upper bound there) [rad/s].
  Eigen::Vector3d gyro_bias_std_error_radps = Eigen::Vector3d::Zero();
  double acc_deviation_mps2 = 0.0;    ///< largest |block mean − mean| of acc
  double gyro_deviation_radps = 0.0;  ///< largest |block mean − mean| of gyro
  double duration_s = 0.0;
  int n_samples = 0;

  /// The initial state at `t_ns` (position, velocity, b_a zero; b_g = gyro_bias). Throws
  /// InputError carrying the report when the window was not static.
  NavState initial_state(TimeNs t_ns) const;
};

/// Gaussian estimate of the gyroscope bias per axis.
struct GyroBiasEstimate {
  Eigen::Vector3d mean_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_radps = Eigen::Vector3d::Zero();
};

/// Earth's rotation rate [rad/s]: at rest the gyroscope reads it on top of its bias, and its
/// body-frame components change as the vehicle turns, so the bias state must absorb up to this.
constexpr double kEarthRateRadps = 7.292115e-5;

/// The bias after a static window: the a-priori bias N(0, prior_sigma²) (turn-on spread from a
/// datasheet, or what a firmware calibration leaves) fused per axis with the window's mean rate
/// as a measurement of σ_m² = gyro_bias_std_error² + kEarthRateRadps². A long quiet window
/// gives ≈ (mean rate, σ_m); a short or vibrating one falls back towards (0, prior_sigma).
GyroBiasEstimate gyro_bias_after_window(const StaticInitResult& window, double prior_sigma_radps);

/// Estimates from `window` (sorted samples); never throws for motion (see is_static/report),
/// InputError for fewer than 2 samples or non-finite values. The accelerometer bias is not
/// separable from the tilt at rest and is left to the estimator (its effect on up_b is
/// |b_a⊥|/g rad).
StaticInitResult static_initialize(const std::vector<ImuSample>& window,
                                   const StaticInitParams& params = {});

}  // namespace lpvimo

// Continuous-time IMU noise model (white noise densities and bias random walks).
#pragma once

#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {

/// Continuous-time densities (docs/conventions.md, "Units"). Discretised at step Δt as
/// white noise σ_d = σ_c/√Δt and bias walk increments σ_b·√Δt. Defaults: a consumer MEMS IMU
/// (the ADIS16448 datasheet values EuRoC ships in imu0/sensor.yaml).
struct ImuNoiseParams {
  double gyro_noise_density = 1.6968e-4;     ///< [rad/s/√Hz]
  double acc_noise_density = 2.0e-3;         ///< [m/s²/√Hz]
  double gyro_bias_random_walk = 1.9393e-5;  ///< [rad/s²/√Hz]
  double acc_bias_random_walk = 3.0e-3;      ///< [m/s³/√Hz]

  /// Reads the four keys above (each optional, ≥ 0); unknown keys are left to the caller's
  /// check_no_unknown_keys(). Throws ConfigError naming the key for negative or non-finite values.
  static ImuNoiseParams load(const ConfigReader& cfg);

  /// Every density multiplied by `factor` (error-model inflation, see docs/imu.md).
  ImuNoiseParams scaled(double factor) const;
};

}  // namespace lpvimo

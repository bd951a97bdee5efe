// The IMU error model of the real-data tests (docs/imu.md, "Error model"): datasheet white-noise
// densities inflated by factors chosen on EuRoC V1_01, then checked on the Crazyflie flights.
// Why inflate: the 1 s prediction errors against the ground truth contain ground-truth error,
// residual time offsets, vibration and scale/misalignment errors that no datasheet density
// covers (VINS-Mono inflates the same IMU's densities 20–40× for the same reason).
#pragma once

#include "lpvimo/imu/imu_noise.hpp"

namespace lpvimo::test {

constexpr double kAccNoiseInflation = 12.0;  ///< × datasheet accelerometer white noise
constexpr double kGyroNoiseInflation = 8.0;  ///< × datasheet gyroscope white noise

/// The model for an IMU with the given datasheet values (bias walks kept at datasheet).
inline ImuNoiseParams inflated_model(ImuNoiseParams datasheet) {
  datasheet.acc_noise_density *= kAccNoiseInflation;
  datasheet.gyro_noise_density *= kGyroNoiseInflation;
  return datasheet;
}

}  // namespace lpvimo::test

#include "lpvimo/imu/imu_noise.hpp"

#include <cmath>

#include "config_check.hpp"

namespace lpvimo {

ImuNoiseParams ImuNoiseParams::load(const ConfigReader& cfg) {
  ImuNoiseParams p;
  imu_detail::get_checked(cfg, "gyro_noise_density", p.gyro_noise_density, true);
  imu_detail::get_checked(cfg, "acc_noise_density", p.acc_noise_density, true);
  imu_detail::get_checked(cfg, "gyro_bias_random_walk", p.gyro_bias_random_walk, true);
  imu_detail::get_checked(cfg, "acc_bias_random_walk", p.acc_bias_random_walk, true);
  return p;
}

ImuNoiseParams ImuNoiseParams::scaled(double factor) const {
  ImuNoiseParams p = *this;
  p.gyro_noise_density *= factor;
  p.acc_noise_density *= factor;
  p.gyro_bias_random_walk *= factor;
  p.acc_bias_random_walk *= factor;
  return p;
}

}  // namespace lpvimo

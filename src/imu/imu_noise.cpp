#include "lpvimo/imu/imu_noise.hpp"

#include <cmath>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {
void get_density(const ConfigReader& cfg, const char* key, double& out) {
  cfg.get(key, out);
  if (!std::isfinite(out) || out < 0.0) {
    throw ConfigError(cfg.where(key) + ": must be a finite density >= 0, got " +
                      std::to_string(out));
  }
}
}  // namespace

ImuNoiseParams ImuNoiseParams::load(const ConfigReader& cfg) {
  ImuNoiseParams p;
  get_density(cfg, "gyro_noise_density", p.gyro_noise_density);
  get_density(cfg, "acc_noise_density", p.acc_noise_density);
  get_density(cfg, "gyro_bias_random_walk", p.gyro_bias_random_walk);
  get_density(cfg, "acc_bias_random_walk", p.acc_bias_random_walk);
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

// Shared set-up of the IMU tests: a simulated flight and preintegration over a window of it.
#pragma once

#include <cmath>
#include <vector>

#include "lpvimo/imu/preintegration.hpp"
#include "lpvimo/sim/imu_simulator.hpp"
#include "lpvimo/sim/smooth_random_trajectory.hpp"

namespace lpvimo::test {

/// A lively trajectory (≈ 1–3 m/s², ≈ 0.5–1 rad/s) starting at an epoch-like stamp.
inline SmoothRandomTrajectoryConfig lively_trajectory(double duration_s, std::uint64_t seed) {
  SmoothRandomTrajectoryConfig c;
  c.t_begin_ns = 1'400'000'000'000'000'000;
  c.duration_s = duration_s;
  c.seed = seed;
  c.harmonics = 3;
  c.position_amplitude_m = 1.0;
  c.rotation_amplitude_rad = 0.5;
  c.min_frequency_hz = 0.1;
  c.max_frequency_hz = 0.6;
  c.R0_w_b = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return c;
}

/// Preintegrates samples[first..last] (inclusive) at the given bias linearisation point.
inline ImuPreintegration preintegrate(const PreintegrationParams& params,
                                      const std::vector<ImuSample>& samples, size_t first,
                                      size_t last, const Eigen::Vector3d& b_a,
                                      const Eigen::Vector3d& b_g) {
  ImuPreintegration pim(params, b_a, b_g);
  for (size_t k = first; k <= last; ++k) pim.add(samples[k]);
  return pim;
}

/// The true NavState (with biases) at sample k of a simulation.
inline NavState true_state(const Trajectory& traj, const SimulatedImu& imu, size_t k) {
  NavState s = traj.state_at(imu.ideal[k].t_ns);
  s.b_a = imu.acc_bias[k];
  s.b_g = imu.gyro_bias[k];
  return s;
}

/// Two-sided 95 % band of the mean of n independent χ²(dof) values (Wilson–Hilferty).
inline std::pair<double, double> chi2_mean_band95(int dof, int n) {
  const double k = static_cast<double>(dof) * n;
  auto q = [k, dof](double z) {
    const double c = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - c + z * std::sqrt(c), 3) / (k / dof);
  };
  return {q(-1.959964), q(1.959964)};
}

/// Constant samples (specific force 0.1 m/s² forward plus gravity, 0.2 rad/s of yaw) at the
/// given stamps [s]: a stream with gaps where the stamps leave them.
inline std::vector<ImuSample> constant_samples_at(const std::vector<double>& t_s) {
  std::vector<ImuSample> out;
  for (const double t : t_s) {
    ImuSample s;
    s.t_ns = s_to_ns(t);
    s.acc_mps2 = Eigen::Vector3d(0.1, 0.0, 9.81);
    s.gyro_radps = Eigen::Vector3d(0.0, 0.0, 0.2);
    out.push_back(s);
  }
  return out;
}

}  // namespace lpvimo::test

#include "lpvimo/sim/imu_simulator.hpp"

#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"
#include "random.hpp"

namespace lpvimo {

ImuSimulator::ImuSimulator(const ImuSimulatorConfig& config) : config_(config) {
  if (!(config.rate_hz > 0.0) || !std::isfinite(config.rate_hz)) {
    throw ConfigError("ImuSimulatorConfig.rate_hz must be > 0, got " +
                      std::to_string(config.rate_hz));
  }
  if (!(config.gravity_mps2 > 0.0) || !std::isfinite(config.gravity_mps2)) {
    throw ConfigError("ImuSimulatorConfig.gravity_mps2 must be > 0, got " +
                      std::to_string(config.gravity_mps2));
  }
}

ImuSample ImuSimulator::ideal_sample(const Kinematics& k, TimeNs t_ns, double gravity_mps2) {
  const Eigen::Vector3d g_w(0.0, 0.0, -gravity_mps2);
  ImuSample s;
  s.t_ns = t_ns;
  s.acc_mps2 = k.T_w_b.quaternion().conjugate() * (k.a_w - g_w);
  s.gyro_radps = k.omega_b;
  return s;
}

SimulatedImu ImuSimulator::simulate(const Trajectory& trajectory) const {
  const TimeNs t0 = trajectory.t_begin_ns();
  const TimeNs t1 = trajectory.t_end_ns();
  const double period_s = 1.0 / config_.rate_hz;
  const ImuNoiseParams& n = config_.noise;
  // White noise of density σ_c averaged over one period has σ_d = σ_c/√Δt; the bias random walk
  // gains N(0, σ_b²·Δt) per period.
  const double sigma_gyro = n.gyro_noise_density / std::sqrt(period_s);
  const double sigma_acc = n.acc_noise_density / std::sqrt(period_s);
  const double sigma_bg = n.gyro_bias_random_walk * std::sqrt(period_s);
  const double sigma_ba = n.acc_bias_random_walk * std::sqrt(period_s);

  sim_detail::PortableRng rng(config_.seed);
  auto normal3 = [&rng]() { return Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()); };

  SimulatedImu out;
  Eigen::Vector3d b_a = config_.initial_acc_bias;
  Eigen::Vector3d b_g = config_.initial_gyro_bias;
  for (long k = 0;; ++k) {
    const TimeNs t =
        t0 + static_cast<TimeNs>(std::llround(static_cast<double>(k) * 1e9 / config_.rate_hz));
    if (t > t1) break;
    if (k > 0) {
      b_a += sigma_ba * normal3();
      b_g += sigma_bg * normal3();
    }
    const ImuSample ideal = ideal_sample(trajectory.at(t), t, config_.gravity_mps2);
    ImuSample noisy = ideal;
    noisy.acc_mps2 += b_a + sigma_acc * normal3();
    noisy.gyro_radps += b_g + sigma_gyro * normal3();
    out.ideal.push_back(ideal);
    out.noisy.push_back(noisy);
    out.acc_bias.push_back(b_a);
    out.gyro_bias.push_back(b_g);
  }
  return out;
}

}  // namespace lpvimo

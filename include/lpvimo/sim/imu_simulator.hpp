// Ideal and noisy IMU readings generated from a ground-truth Trajectory.
//
//   ideal:  acc = R_w_bᵀ·(a_w − g_w),  gyro = ω_b          (g_w = (0, 0, −gravity_mps2))
//   noisy:  ideal + b(t_k) + n_k,  n_k ~ N(0, σ_c²/Δt) per axis (white noise of density σ_c,
//           averaged over one sample period), b(t_{k+1}) = b(t_k) + N(0, σ_b²·Δt) per axis.
// Deterministic for a seed (mt19937_64 with a portable Box–Muller transform).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lpvimo/imu/imu_noise.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/sim/trajectory.hpp"

namespace lpvimo {

/// Settings of one simulated IMU.
struct ImuSimulatorConfig {
  double rate_hz = 200.0;                                       ///< sample rate [Hz]
  ImuNoiseParams noise;                                         ///< continuous-time densities
  double gravity_mps2 = 9.81;                                   ///< |g| [m/s²]
  Eigen::Vector3d initial_acc_bias = Eigen::Vector3d::Zero();   ///< b_a at the first sample [m/s²]
  Eigen::Vector3d initial_gyro_bias = Eigen::Vector3d::Zero();  ///< b_g at the first sample [rad/s]
  std::uint64_t seed = 1;                                       ///< random seed
};

/// Output of ImuSimulator::simulate(): all vectors have one entry per sample.
struct SimulatedImu {
  std::vector<ImuSample> ideal;            ///< noise- and bias-free readings
  std::vector<ImuSample> noisy;            ///< readings with biases and white noise
  std::vector<Eigen::Vector3d> acc_bias;   ///< true accelerometer bias at each sample [m/s²]
  std::vector<Eigen::Vector3d> gyro_bias;  ///< true gyroscope bias at each sample [rad/s]
};

/// Samples a Trajectory at a fixed rate from t_begin to t_end (inclusive when on the grid).
class ImuSimulator {
 public:
  /// Throws ConfigError for a non-positive rate or gravity.
  explicit ImuSimulator(const ImuSimulatorConfig& config);

  /// Ideal and noisy readings on the grid t_k = t_begin + round(k·10⁹/rate_hz) ns.
  SimulatedImu simulate(const Trajectory& trajectory) const;

  /// The ideal (noise-free, bias-free) reading of the motion `k` at t_ns.
  static ImuSample ideal_sample(const Kinematics& k, TimeNs t_ns, double gravity_mps2);

  const ImuSimulatorConfig& config() const { return config_; }

 private:
  ImuSimulatorConfig config_;
};

}  // namespace lpvimo

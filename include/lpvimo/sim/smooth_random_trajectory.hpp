// A smooth random trajectory for tests and simulation: each position axis and each component
// of a rotation vector φ(t) is a sum of sinusoids with random amplitude, frequency and phase,
//   p_w_b(t) = p0 + Σ A·sin(2πf·τ + ϕ),   R_w_b(t) = R0·Exp(φ(t)),   τ = t − t_begin,
// so every derivative is analytic: v, a by differentiating the sums, ω_b = J_r(φ)·φ̇.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "lpvimo/sim/trajectory.hpp"

namespace lpvimo {

/// Shape of a SmoothRandomTrajectory.
struct SmoothRandomTrajectoryConfig {
  TimeNs t_begin_ns = 0;                ///< first valid time [ns]
  double duration_s = 10.0;             ///< length [s]
  int harmonics = 3;                    ///< sinusoids per axis
  double position_amplitude_m = 1.0;    ///< amplitude bound per sinusoid [m]
  double rotation_amplitude_rad = 0.3;  ///< amplitude bound per sinusoid [rad] (keep Σ < π)
  double min_frequency_hz = 0.05;       ///< frequency range of the sinusoids [Hz]
  double max_frequency_hz = 0.5;
  Eigen::Vector3d p0_w = Eigen::Vector3d::Zero();        ///< mean position [m]
  Eigen::Matrix3d R0_w_b = Eigen::Matrix3d::Identity();  ///< base orientation
  std::uint64_t seed = 1;                                ///< random seed
};

class SmoothRandomTrajectory final : public Trajectory {
 public:
  /// Throws ConfigError for a non-positive duration, harmonics < 0 or rotation amplitudes
  /// that could reach |φ| ≥ π.
  explicit SmoothRandomTrajectory(const SmoothRandomTrajectoryConfig& config);

  TimeNs t_begin_ns() const override { return t_begin_ns_; }
  TimeNs t_end_ns() const override { return t_end_ns_; }
  Kinematics at(TimeNs t_ns) const override;

 private:
  struct Sinusoid {
    int axis;  // 0..2 position, 3..5 rotation vector
    double amplitude, omega_radps, phase_rad;
  };
  TimeNs t_begin_ns_;
  TimeNs t_end_ns_;
  Eigen::Vector3d p0_w_;
  Eigen::Matrix3d R0_w_b_;
  std::vector<Sinusoid> terms_;
};

}  // namespace lpvimo

#include "lpvimo/sim/smooth_random_trajectory.hpp"

#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "random.hpp"

namespace lpvimo {

SmoothRandomTrajectory::SmoothRandomTrajectory(const SmoothRandomTrajectoryConfig& c)
    : t_begin_ns_(c.t_begin_ns),
      t_end_ns_(c.t_begin_ns + s_to_ns(c.duration_s)),
      p0_w_(c.p0_w),
      R0_w_b_(orthonormalize(c.R0_w_b)) {
  if (!(c.duration_s > 0.0)) {
    throw ConfigError("SmoothRandomTrajectoryConfig.duration_s must be > 0, got " +
                      std::to_string(c.duration_s));
  }
  if (c.harmonics < 0) {
    throw ConfigError("SmoothRandomTrajectoryConfig.harmonics must be >= 0");
  }
  // |φ| ≤ √3·harmonics·amplitude must stay below π, where Exp stops being injective.
  if (std::sqrt(3.0) * c.harmonics * std::abs(c.rotation_amplitude_rad) >= M_PI) {
    throw ConfigError(
        "SmoothRandomTrajectoryConfig: sqrt(3)*harmonics*rotation_amplitude_rad must be < pi");
  }
  if (!(c.min_frequency_hz >= 0.0) || c.max_frequency_hz < c.min_frequency_hz) {
    throw ConfigError(
        "SmoothRandomTrajectoryConfig: need 0 <= min_frequency_hz <= max_frequency_hz");
  }
  sim_detail::PortableRng rng(c.seed);
  for (int axis = 0; axis < 6; ++axis) {
    const double amp = axis < 3 ? c.position_amplitude_m : c.rotation_amplitude_rad;
    for (int h = 0; h < c.harmonics; ++h) {
      Sinusoid s;
      s.axis = axis;
      s.amplitude = rng.uniform(-amp, amp);
      s.omega_radps = 2.0 * M_PI * rng.uniform(c.min_frequency_hz, c.max_frequency_hz);
      s.phase_rad = rng.uniform(0.0, 2.0 * M_PI);
      terms_.push_back(s);
    }
  }
}

Kinematics SmoothRandomTrajectory::at(TimeNs t_ns) const {
  if (t_ns < t_begin_ns_ || t_ns > t_end_ns_) {
    throw InputError("SmoothRandomTrajectory::at: stamp " + std::to_string(t_ns) + " ns outside [" +
                     std::to_string(t_begin_ns_) + ", " + std::to_string(t_end_ns_) + "] ns");
  }
  const double tau = ns_to_s(t_ns - t_begin_ns_);
  // Value, first and second derivative of the six sums.
  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> df = f, d2f = f;
  for (const Sinusoid& s : terms_) {
    const double arg = s.omega_radps * tau + s.phase_rad;
    f(s.axis) += s.amplitude * std::sin(arg);
    df(s.axis) += s.amplitude * s.omega_radps * std::cos(arg);
    d2f(s.axis) -= s.amplitude * s.omega_radps * s.omega_radps * std::sin(arg);
  }
  const Eigen::Vector3d phi = f.tail<3>();
  Kinematics k;
  k.T_w_b = SE3(Eigen::Matrix3d(R0_w_b_ * so3_exp(phi)), Eigen::Vector3d(p0_w_ + f.head<3>()));
  k.v_w = df.head<3>();
  k.a_w = d2f.head<3>();
  // R = R0·Exp(φ):  Rᵀ·Ṙ = [J_r(φ)·φ̇]×.
  k.omega_b = so3_right_jacobian(phi) * df.tail<3>();
  return k;
}

}  // namespace lpvimo

#include "lpvimo/sim/imu_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/smooth_random_trajectory.hpp"

namespace lpvimo {
namespace {

SmoothRandomTrajectoryConfig test_trajectory(double duration_s, std::uint64_t seed) {
  SmoothRandomTrajectoryConfig c;
  c.duration_s = duration_s;
  c.seed = seed;
  c.t_begin_ns = 1'400'000'000'000'000'000;  // an epoch-like stamp: differences must stay exact
  return c;
}

// v and a and ω_b of the analytic trajectory agree with central differences of its pose.
TEST(SmoothRandomTrajectory, DerivativesMatchFiniteDifferences) {
  const SmoothRandomTrajectory traj(test_trajectory(5.0, 7));
  const TimeNs h_ns = 100'000;  // 0.1 ms
  const double h = ns_to_s(h_ns);
  for (double tau : {0.5, 1.7, 3.3, 4.2}) {
    const TimeNs t = traj.t_begin_ns() + s_to_ns(tau);
    const Kinematics k = traj.at(t), kp = traj.at(t + h_ns), km = traj.at(t - h_ns);
    const Eigen::Vector3d v_fd = (kp.T_w_b.translation() - km.T_w_b.translation()) / (2 * h);
    const Eigen::Vector3d a_fd = (kp.v_w - km.v_w) / (2 * h);
    const Eigen::Vector3d w_fd =
        so3_log(km.T_w_b.rotation().transpose() * kp.T_w_b.rotation()) / (2 * h);
    EXPECT_LT((v_fd - k.v_w).norm(), 1e-6);
    EXPECT_LT((a_fd - k.a_w).norm(), 1e-5);
    EXPECT_LT((w_fd - k.omega_b).norm(), 1e-6);
  }
  EXPECT_THROW(traj.at(traj.t_end_ns() + 1), InputError);
}

TEST(ImuSimulator, StaticBodyReadsGravityUp) {
  SmoothRandomTrajectoryConfig c = test_trajectory(1.0, 1);
  c.harmonics = 0;
  c.R0_w_b = rotation_from_rpy(0.0, -M_PI / 2, 0.0);  // body x up, like EuRoC's ADIS16448
  const SmoothRandomTrajectory traj(c);
  ImuSimulatorConfig sc;
  sc.gravity_mps2 = 9.80665;
  const SimulatedImu imu = ImuSimulator(sc).simulate(traj);
  ASSERT_EQ(imu.ideal.size(), 201u);
  EXPECT_EQ(imu.ideal.back().t_ns, traj.t_end_ns());
  EXPECT_LT((imu.ideal[10].acc_mps2 - Eigen::Vector3d(9.80665, 0, 0)).norm(), 1e-12);
  EXPECT_LT(imu.ideal[10].gyro_radps.norm(), 1e-15);
}

TEST(ImuSimulator, DeterministicAndNoiseMatchesDiscretisedDensities) {
  const SmoothRandomTrajectory traj(test_trajectory(50.0, 3));
  ImuSimulatorConfig sc;
  sc.rate_hz = 400.0;
  sc.seed = 11;
  sc.initial_acc_bias = Eigen::Vector3d(0.1, -0.2, 0.05);
  sc.initial_gyro_bias = Eigen::Vector3d(0.01, 0.0, -0.02);
  const SimulatedImu a = ImuSimulator(sc).simulate(traj);
  const SimulatedImu b = ImuSimulator(sc).simulate(traj);
  ASSERT_EQ(a.noisy.size(), b.noisy.size());
  for (size_t k = 0; k < a.noisy.size(); k += 97) {
    EXPECT_EQ(a.noisy[k].acc_mps2, b.noisy[k].acc_mps2);
    EXPECT_EQ(a.noisy[k].gyro_radps, b.noisy[k].gyro_radps);
  }
  EXPECT_EQ(a.acc_bias.front(), sc.initial_acc_bias);
  EXPECT_EQ(a.gyro_bias.front(), sc.initial_gyro_bias);

  // White noise: std of (noisy − ideal − bias) is σ_c/√Δt. Bias walk: increments have std σ_b√Δt.
  const double dt = 1.0 / sc.rate_hz;
  double s2_acc = 0, s2_gyro = 0, s2_ba = 0, s2_bg = 0;
  const size_t n = a.noisy.size();
  for (size_t k = 0; k < n; ++k) {
    s2_acc += (a.noisy[k].acc_mps2 - a.ideal[k].acc_mps2 - a.acc_bias[k]).squaredNorm();
    s2_gyro += (a.noisy[k].gyro_radps - a.ideal[k].gyro_radps - a.gyro_bias[k]).squaredNorm();
    if (k > 0) {
      s2_ba += (a.acc_bias[k] - a.acc_bias[k - 1]).squaredNorm();
      s2_bg += (a.gyro_bias[k] - a.gyro_bias[k - 1]).squaredNorm();
    }
  }
  const double m = 3.0 * n;  // 60k values: the std estimate is good to ~0.3 %, test 2 %
  EXPECT_NEAR(std::sqrt(s2_acc / m), sc.noise.acc_noise_density / std::sqrt(dt),
              0.02 * sc.noise.acc_noise_density / std::sqrt(dt));
  EXPECT_NEAR(std::sqrt(s2_gyro / m), sc.noise.gyro_noise_density / std::sqrt(dt),
              0.02 * sc.noise.gyro_noise_density / std::sqrt(dt));
  EXPECT_NEAR(std::sqrt(s2_ba / (m - 3)), sc.noise.acc_bias_random_walk * std::sqrt(dt),
              0.02 * sc.noise.acc_bias_random_walk * std::sqrt(dt));
  EXPECT_NEAR(std::sqrt(s2_bg / (m - 3)), sc.noise.gyro_bias_random_walk * std::sqrt(dt),
              0.02 * sc.noise.gyro_bias_random_walk * std::sqrt(dt));
}

TEST(ImuSimulator, RejectsBadConfig) {
  ImuSimulatorConfig sc;
  sc.rate_hz = 0.0;
  EXPECT_THROW(ImuSimulator{sc}, ConfigError);
  SmoothRandomTrajectoryConfig c;
  c.rotation_amplitude_rad = 1.0;
  EXPECT_THROW(SmoothRandomTrajectory{c}, ConfigError);
}

}  // namespace
}  // namespace lpvimo

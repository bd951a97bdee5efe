#include "lpvimo/imu/static_init.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "asl_csv.hpp"
#include "imu_test_util.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

// A body at rest with x up (EuRoC-like mounting), noisy IMU with a gyro bias.
TEST(StaticInit, FindsGravityAndGyroBiasForAnyMounting) {
  for (const Eigen::Matrix3d& R0 :
       {rotation_from_rpy(0.0, -M_PI / 2, 0.7), rotation_from_rpy(2.5, 0.3, -1.0),
        Eigen::Matrix3d(Eigen::Matrix3d::Identity())}) {
    SmoothRandomTrajectoryConfig c = test::lively_trajectory(2.0, 1);
    c.harmonics = 0;
    c.R0_w_b = R0;
    const SmoothRandomTrajectory traj(c);
    ImuSimulatorConfig sc;
    sc.initial_gyro_bias = Eigen::Vector3d(0.003, -0.02, 0.077);
    const SimulatedImu imu = ImuSimulator(sc).simulate(traj);
    const StaticInitResult r = static_initialize(imu.noisy);
    EXPECT_TRUE(r.is_static) << r.report;
    const Eigen::Vector3d up_true = R0.transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_LT(angle_deg(r.up_b, up_true), 0.1);  // noise + 2 s of acc bias walk
    EXPECT_LT((r.gyro_bias - sc.initial_gyro_bias).norm(), 5e-4);
    const NavState s = r.initial_state(traj.t_begin_ns());
    EXPECT_LT((s.R_w_b() * r.up_b - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
    EXPECT_NEAR(yaw_of(s.R_w_b()), 0.0, 1e-9);
    EXPECT_EQ(s.b_g, r.gyro_bias);
  }
}

TEST(StaticInit, ReportsAMovingStart) {
  const SmoothRandomTrajectory traj(test::lively_trajectory(2.0, 4));
  const SimulatedImu imu = ImuSimulator(ImuSimulatorConfig{}).simulate(traj);
  const StaticInitResult r = static_initialize(imu.noisy);
  EXPECT_FALSE(r.is_static);
  EXPECT_NE(r.report.find("FAIL"), std::string::npos) << r.report;
  try {
    r.initial_state(0);
    ADD_FAILURE() << "initial_state on a moving start must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("NOT static"), std::string::npos) << e.what();
  }
  EXPECT_THROW(static_initialize({}), InputError);
}

// The fusion is the product of two Gaussians; check it on the three cases that pin it down.
TEST(StaticInit, GyroBiasAfterWindowFusesThePriorWithTheMeanRate) {
  StaticInitResult w;
  w.gyro_bias = Eigen::Vector3d(0.01, -0.02, 0.003);
  const double earth2 = kEarthRateRadps * kEarthRateRadps;
  // x: a quiet window (σ_m ≪ prior), y: a vibrating one (σ_m ≫ prior), z: equal variances.
  w.gyro_bias_std_error_radps = Eigen::Vector3d(1e-4, 0.5, std::sqrt(std::pow(2e-3, 2) - earth2));
  const GyroBiasEstimate e = gyro_bias_after_window(w, 2e-3);
  const double sx = std::sqrt(1e-8 + earth2);
  const double var_x = 1.0 / (1.0 / 4e-6 + 1.0 / (sx * sx));
  EXPECT_NEAR(e.sigma_radps.x(), std::sqrt(var_x), 1e-12);
  EXPECT_NEAR(e.mean_radps.x(), var_x / (sx * sx) * 0.01, 1e-12);
  EXPECT_GT(e.mean_radps.x(), 0.0099);       // the window decides
  EXPECT_NEAR(e.mean_radps.y(), 0.0, 1e-6);  // the prior decides
  EXPECT_NEAR(e.sigma_radps.y(), 2e-3, 1e-7);
  EXPECT_NEAR(e.mean_radps.z(), 0.0015, 1e-12);  // half way, σ/√2
  EXPECT_NEAR(e.sigma_radps.z(), 2e-3 / std::sqrt(2.0), 1e-12);
  EXPECT_THROW(gyro_bias_after_window(w, 0.0), InputError);
}

// Over many 1 s windows at rest with white gyro noise and biases drawn from the prior, the
// estimate's error must match its σ: mean of (error/σ)² ≈ 1 per axis (χ² with 3·N dof).
TEST(StaticInit, GyroBiasAfterWindowIsConsistentOnSimulatedWindows) {
  SmoothRandomTrajectoryConfig c = test::lively_trajectory(1.0, 1);
  c.harmonics = 0;
  const SmoothRandomTrajectory traj(c);
  const double prior_sigma = 2e-4;  // comparable to σ_g/√T, so both terms matter
  std::mt19937_64 rng(7);
  std::normal_distribution<double> prior(0.0, prior_sigma);
  const int n = 200;
  double sum_sq = 0.0;
  for (int k = 0; k < n; ++k) {
    ImuSimulatorConfig sc;
    sc.seed = 100 + k;
    sc.initial_gyro_bias = Eigen::Vector3d(prior(rng), prior(rng), prior(rng));
    const StaticInitResult r = static_initialize(ImuSimulator(sc).simulate(traj).noisy);
    ASSERT_TRUE(r.is_static) << r.report;
    const GyroBiasEstimate e = gyro_bias_after_window(r, prior_sigma);
    sum_sq += (e.mean_radps - sc.initial_gyro_bias).cwiseQuotient(e.sigma_radps).squaredNorm();
  }
  // χ²(600)/600 has σ ≈ 0.058; the Earth-rate term (absent in the simulation) makes σ a little
  // conservative, so the ratio sits slightly below 1.
  const double ratio = sum_sq / (3.0 * n);
  std::printf("mean (error/sigma)^2 = %.3f over %d windows\n", ratio, n);
  EXPECT_GT(ratio, 0.6);
  EXPECT_LT(ratio, 1.2);
}

// EuRoC V1_01: the MAV rests for its first seconds (x axis roughly up). Compare with vicon2gt.
TEST(StaticInit, EurocStartMatchesGroundTruth) {
  LPVIMO_REQUIRE_DATA(dir, "euroc_v101/mav0");
  const std::vector<ImuSample> imu = test::read_asl_imu(dir + "/imu0/data.csv");
  const std::vector<NavState> gt =
      test::read_asl_groundtruth(dir + "/state_groundtruth_estimate0/data.csv");
  const std::vector<ImuSample> still(imu.begin(), imu.begin() + 400);  // 2 s
  const StaticInitResult r = static_initialize(still);
  std::printf("%s", r.report.c_str());
  ASSERT_TRUE(r.is_static);
  const Eigen::Vector3d up_gt = gt[0].R_w_b().transpose() * Eigen::Vector3d::UnitZ();
  const double tilt_err = angle_deg(r.up_b, up_gt);
  // With the ground-truth accelerometer bias removed the direction should agree better still.
  Eigen::Vector3d acc_unbiased = r.acc_mean_mps2 - gt[0].b_a;
  const double tilt_err_unbiased = angle_deg(acc_unbiased, up_gt);
  std::printf(
      "EuRoC static init: up_b error %.3f deg (%.3f deg with GT b_a removed), gyro bias "
      "error %.2e rad/s, up_b = [%.3f %.3f %.3f]\n",
      tilt_err, tilt_err_unbiased, (r.gyro_bias - gt[0].b_g).norm(), r.up_b.x(), r.up_b.y(),
      r.up_b.z());
  EXPECT_GT(r.up_b.x(), 0.9);  // x roughly up
  EXPECT_LT(tilt_err, 1.0);
  EXPECT_LT((r.gyro_bias - gt[0].b_g).norm(), 2e-3);
  // The fused bias (prior 5e-3 rad/s, the estimator's default) against vicon2gt's, per axis in
  // units of its own σ: vibration (raw std up to 0.06 rad/s) is in the standard error.
  const GyroBiasEstimate fused = gyro_bias_after_window(r, 5e-3);
  const Eigen::Vector3d z = (fused.mean_radps - gt[0].b_g).cwiseQuotient(fused.sigma_radps);
  std::printf("fused gyro bias error / sigma = (%.2f, %.2f, %.2f), sigma (%.1e, %.1e, %.1e)\n",
              z.x(), z.y(), z.z(), fused.sigma_radps.x(), fused.sigma_radps.y(),
              fused.sigma_radps.z());
  EXPECT_LT(z.cwiseAbs().maxCoeff(), 4.0);
  // In flight the same test reports motion.
  const std::vector<ImuSample> flying(imu.begin() + 6000, imu.begin() + 6400);
  const StaticInitResult f = static_initialize(flying);
  EXPECT_FALSE(f.is_static) << f.report;
}

}  // namespace
}  // namespace lpvimo

namespace lpvimo {
namespace {

// The Crazyflie flights do not start at rest (the drone yaws at ~0.1 rad/s in its first second,
// confirmed by the mocap): a static initialisation requested there must be refused.
TEST(StaticInit, CrazyflieStartIsReportedAsMoving) {
  LPVIMO_REQUIRE_DATA(dir, "util/0425-traj17");
  const std::vector<ImuSample> imu = test::read_asl_imu(dir + "/imu0/data.csv");
  const std::vector<NavState> gt =
      test::read_asl_groundtruth(dir + "/state_groundtruth_estimate0/data.csv");
  std::vector<ImuSample> first;
  for (const ImuSample& s : imu) {
    if (s.t_ns - imu.front().t_ns < kNsPerSecond) first.push_back(s);
  }
  const StaticInitResult r = static_initialize(first);
  std::printf("%s", r.report.c_str());
  EXPECT_FALSE(r.is_static);
  EXPECT_THROW(r.initial_state(first.front().t_ns), InputError);
  // The mocap turns by more than a static body's noise over the same second.
  size_t j = 0;
  while (gt[j].t_ns < first.back().t_ns) ++j;
  const double turned_deg =
      so3_log(gt[0].R_w_b().transpose() * gt[j].R_w_b()).norm() * 180.0 / M_PI;
  std::printf("Crazyflie traj17: mocap turns %.2f deg in the first second\n", turned_deg);
  EXPECT_GT(turned_deg, 2.0);
}

TEST(StaticInit, LoadsParamsAndRejectsBadValues) {
  const StaticInitParams p = StaticInitParams::load(
      ConfigReader::from_string("block_s: 0.5\nmax_gyro_deviation_radps: 0.05", "init.yaml"));
  EXPECT_EQ(p.block_s, 0.5);
  EXPECT_EQ(p.max_gyro_deviation_radps, 0.05);
  EXPECT_EQ(p.gravity_mps2, 9.81);
  try {
    StaticInitParams::load(ConfigReader::from_string("block_s: 0", "init.yaml"));
    ADD_FAILURE() << "block_s = 0 must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("block_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lpvimo

#include "lpvimo/aiding/magnetometer_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lpvimo/aiding/magnetometer_gate.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "mag_test_util.hpp"

namespace lpvimo {
namespace {

constexpr double kDeg = M_PI / 180.0;

const SE3 kTbm(rotation_from_rpy(0.1, -0.2, 0.7), Eigen::Vector3d(0.05, 0.0, 0.1));

TEST(MagnetometerModel, CalibrationInvertsTheSensorModel) {
  MagnetometerSimConfig sim;
  sim.noise_uT = 0.0;
  const MagnetometerModel model(test::calib_of(sim, kTbm));
  EXPECT_LT((model.field_w() - sim.earth_field_w()).norm(), 1e-9);
  World world;
  world.finalize();
  std::mt19937_64 rng(1);
  const SE3 T_w_b(rotation_from_rpy(0.3, 0.2, 2.1), Eigen::Vector3d(1, 2, 0));
  const MagSample s = simulate_magnetometer(sim, world, T_w_b * kTbm, 0, rng);
  const Eigen::Vector3d B_b = model.calibrated_b(s.field_uT);
  EXPECT_LT((T_w_b.rotation() * B_b - sim.earth_field_w()).norm(), 1e-9);
}

TEST(MagnetometerModel, YawErrorIsTheMissingYawForAnyTilt) {
  MagnetometerSimConfig sim;
  sim.noise_uT = 0.0;
  const MagnetometerModel model(test::calib_of(sim, kTbm));
  World world;
  world.finalize();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    // EuRoC-like bodies too: large tilts (x up) must not matter.
    const Eigen::Matrix3d R_true = rotation_from_rpy(1.4 * u(rng), 1.4 * u(rng), M_PI * u(rng));
    const MagSample s = simulate_magnetometer(sim, world, SE3(R_true, {0, 0, 0}) * kTbm, 0, rng);
    const Eigen::Vector3d B_b = model.calibrated_b(s.field_uT);
    const double yaw_off = 2.5 * u(rng);
    const Eigen::Matrix3d R_est = so3_exp(Eigen::Vector3d(0, 0, yaw_off)) * R_true;
    EXPECT_NEAR(model.yaw_error(B_b, R_est), wrap_angle(-yaw_off), 1e-9);
    EXPECT_LT(so3_log(model.initial_attitude(B_b, R_est).transpose() * R_true).norm(), 1e-9);
    EXPECT_NEAR(model.measured_inclination(B_b, R_true), sim.inclination_deg * kDeg, 1e-9);
  }
}

TEST(MagnetometerModel, InitialHeadingFromANoisyStaticWindow) {
  MagnetometerSimConfig sim;  // 0.1 µT noise
  const MagnetometerModel model(test::calib_of(sim, kTbm));
  World world;
  world.finalize();
  std::mt19937_64 rng(3);
  const Eigen::Matrix3d R_true = rotation_from_rpy(0.05, -0.03, 1.2);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<MagSample> window;
  const int n = 50;  // 1 s at 50 Hz
  for (int i = 0; i < n; ++i) {
    window.push_back(simulate_magnetometer(sim, world, SE3(R_true, {0, 0, 0}) * kTbm, i, rng));
    mean += model.calibrated_b(window.back().field_uT);
  }
  mean /= n;
  // Tilt from gravity only: the true attitude with the yaw removed.
  const Eigen::Matrix3d R_tilt = so3_exp(Eigen::Vector3d(0, 0, -1.2)) * R_true;
  const Eigen::Matrix3d R0 = model.initial_attitude(mean, R_tilt);
  EXPECT_NEAR(wrap_angle(yaw_of(R0) - 1.2), 0.0, 0.2 * kDeg);
  EXPECT_NEAR(model.measured_yaw(mean, R_tilt), yaw_of(R_true), 0.2 * kDeg);
  EXPECT_LT((model.initial_attitude(window, R_tilt) - R0).norm(), 1e-12);
  EXPECT_THROW(model.initial_attitude(std::vector<MagSample>{}, R_tilt), InputError);
  window[3].field_uT.x() = NAN;
  EXPECT_THROW(model.initial_attitude(window, R_tilt), InputError);
}

TEST(MagnetometerModel, RejectsABadCalibration) {
  MagCalib c;
  EXPECT_THROW(MagnetometerModel{c}, ConfigError);  // field 0
  c.field_uT = 50;
  c.soft_iron.setZero();
  EXPECT_THROW(MagnetometerModel{c}, ConfigError);
}

// A walk through a steel pole's disturbance zone: the gates reject the strongly disturbed
// readings and accept the clean ones, each gate counting its rejections.
TEST(MagnetometerGate, RejectsDisturbanceZonesAndAcceptsCleanField) {
  MagnetometerSimConfig sim;
  const MagnetometerModel model(test::calib_of(sim, kTbm));
  World world;
  world.disturbances.push_back(
      {Eigen::Vector3d(10, 0, 1), 1.5, Eigen::Vector3d(0.6, -0.4, 1.0) * 40.0});
  world.finalize();
  MagnetometerGate gate(model, MagnetometerGateConfig{});
  std::mt19937_64 rng(4);
  std::normal_distribution<double> att_err(0.0, 0.5 * kDeg);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int inside = 0, inside_rejected = 0, outside = 0, outside_accepted = 0;
  for (int i = 0; i <= 2000; ++i) {
    const Eigen::Vector3d p(0.01 * i, 0.3 * std::sin(0.01 * i), 1.0);  // 0 → 20 m along x
    const Eigen::Matrix3d R_true = rotation_from_rpy(0.2 * u(rng), 0.2 * u(rng), M_PI * u(rng));
    const MagSample s = simulate_magnetometer(sim, world, SE3(R_true, p) * kTbm, i, rng);
    // The estimator's attitude carries a small error.
    const Eigen::Matrix3d R_est =
        R_true * so3_exp(Eigen::Vector3d(att_err(rng), att_err(rng), att_err(rng)));
    const bool ok = gate.evaluate(model.calibrated_b(s.field_uT), R_est).accepted();
    const double disturbance = world.disturbance_uT(p).norm();
    if (disturbance > 8.0) {
      ++inside;
      inside_rejected += ok ? 0 : 1;
    } else if (disturbance < 0.5) {
      ++outside;
      outside_accepted += ok ? 1 : 0;
    }
  }
  ASSERT_GT(inside, 100);
  ASSERT_GT(outside, 1000);
  EXPECT_GE(inside_rejected, 0.97 * inside);
  EXPECT_GE(outside_accepted, 0.99 * outside);
  const MagnetometerGateCounts& c = gate.counts();
  EXPECT_EQ(c.evaluated, 2001u);
  EXPECT_GT(c.rejected_norm, 0u);
  EXPECT_GT(c.rejected_dip, 0u);
  EXPECT_GT(c.rejected_heading, 0u);
  std::printf(
      "mag gates: inside %d (rejected %d), outside %d (accepted %d); rejections norm %zu "
      "dip %zu heading %zu\n",
      inside, inside_rejected, outside, outside_accepted, c.rejected_norm, c.rejected_dip,
      c.rejected_heading);
}

TEST(MagnetometerGate, HeadingGateFollowsTheEstimatedHeading) {
  MagnetometerSimConfig sim;
  sim.noise_uT = 0.0;
  const MagnetometerModel model(test::calib_of(sim, kTbm));
  World world;
  world.finalize();
  std::mt19937_64 rng(5);
  const Eigen::Matrix3d R_true = rotation_from_rpy(0.1, 0.1, 0.4);
  const Eigen::Vector3d B_b = model.calibrated_b(
      simulate_magnetometer(sim, world, SE3(R_true, {0, 0, 0}) * kTbm, 0, rng).field_uT);
  MagnetometerGate gate(model, MagnetometerGateConfig{});
  const auto yawed = [&](double deg) -> Eigen::Matrix3d {
    return so3_exp(Eigen::Vector3d(0, 0, deg * kDeg)) * R_true;
  };
  EXPECT_TRUE(gate.evaluate(B_b, yawed(9.0)).accepted());
  EXPECT_FALSE(gate.evaluate(B_b, yawed(11.0)).heading_ok);
  EXPECT_TRUE(gate.evaluate(B_b, yawed(11.0), /*check_heading=*/false).accepted());
  EXPECT_EQ(gate.counts().rejected_heading, 1u);
  EXPECT_EQ(gate.counts().rejected_norm + gate.counts().rejected_dip, 0u);
}

}  // namespace
}  // namespace lpvimo

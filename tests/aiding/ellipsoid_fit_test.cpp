#include "lpvimo/aiding/ellipsoid_fit.hpp"

#include <gtest/gtest.h>

#include <random>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/magnetometer_simulator.hpp"

namespace lpvimo {
namespace {

// A calibration dance: yaw sweeps at several roll/pitch tilts, as done by hand.
std::vector<Eigen::Vector3d> rotation_sequence(const MagnetometerSimConfig& sim, unsigned seed) {
  World world;
  world.finalize();
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> out;
  for (double roll = -2.5; roll <= 2.51; roll += 0.5) {
    for (double pitch = -1.2; pitch <= 1.21; pitch += 0.4) {
      for (double yaw = -3.0; yaw < 3.1; yaw += 0.6) {
        const SE3 T(rotation_from_rpy(roll, pitch, yaw), Eigen::Vector3d::Zero());
        out.push_back(simulate_magnetometer(sim, world, T, 0, rng).field_uT);
      }
    }
  }
  return out;
}

TEST(EllipsoidFit, RecoversHardAndSoftIronFromARotationSequence) {
  const MagnetometerSimConfig sim;  // h = (3.5, −2, 5) µT, symmetric S, 0.1 µT noise
  const auto readings = rotation_sequence(sim, 11);
  const EllipsoidFit fit = fit_ellipsoid(readings, sim.field_uT);
  EXPECT_EQ(fit.samples, readings.size());
  EXPECT_LT((fit.hard_iron_uT - sim.hard_iron_uT).norm(), 0.05);
  EXPECT_LT((fit.soft_iron - sim.soft_iron).norm(), 2e-3);
  EXPECT_NEAR(fit.field_uT, sim.field_uT, 1e-12);
  EXPECT_LT(fit.norm_rms_uT, 0.15);  // the noise is 0.1 µT per axis
  EXPECT_GT(fit.norm_rms_uT, 0.03);
  std::printf(
      "ellipsoid fit: %zu readings, |Δh| %.4f µT, |ΔS| %.5f, rms %.4f µT, max %.4f µT, "
      "cond %.1f\n",
      fit.samples, (fit.hard_iron_uT - sim.hard_iron_uT).norm(),
      (fit.soft_iron - sim.soft_iron).norm(), fit.norm_rms_uT, fit.norm_max_uT, fit.condition);
}

TEST(EllipsoidFit, UnknownFieldKeepsUnitDeterminant) {
  MagnetometerSimConfig sim;
  sim.noise_uT = 0.0;
  const EllipsoidFit fit = fit_ellipsoid(rotation_sequence(sim, 12), 0.0);
  EXPECT_NEAR(fit.soft_iron.determinant(), 1.0, 1e-9);
  const double det_true = sim.soft_iron.determinant();
  EXPECT_NEAR(fit.field_uT, sim.field_uT * std::cbrt(det_true), 1e-6);
  EXPECT_LT(fit.norm_rms_uT, 1e-8);
}

TEST(EllipsoidFit, RejectsDegenerateSequences) {
  const MagnetometerSimConfig sim;
  EXPECT_THROW(fit_ellipsoid({Eigen::Vector3d(1, 2, 3)}), InputError);
  // Yaw only, level: the readings lie on one circle, not an ellipsoid.
  World world;
  world.finalize();
  std::mt19937_64 rng(13);
  std::vector<Eigen::Vector3d> circle;
  for (int i = 0; i < 100; ++i) {
    const SE3 T(rotation_from_rpy(0, 0, 0.0628 * i), Eigen::Vector3d::Zero());
    circle.push_back(simulate_magnetometer(sim, world, T, 0, rng).field_uT);
  }
  try {
    const EllipsoidFit f = fit_ellipsoid(circle, sim.field_uT);
    ADD_FAILURE() << "no InputError; cond " << f.condition << " rms " << f.norm_rms_uT << " h "
                  << f.hard_iron_uT.transpose();
  } catch (const InputError& e) {
    std::printf("degenerate: %s\n", e.what());
  }
}

}  // namespace
}  // namespace lpvimo

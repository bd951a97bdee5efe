#include "lpvimo/aiding/ellipsoid_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>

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

// Full rotation circles of `steps` readings each: a level yaw spin, then spins about the given
// body axes ('r' roll, 'p' pitch; the pitch spin starts yawed by 0.8 rad, as by hand).
std::vector<Eigen::Vector3d> spins(const MagnetometerSimConfig& sim, const std::string& axes,
                                   int steps, unsigned seed) {
  World world;
  world.finalize();
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> out;
  for (const char axis : "y" + axes) {
    for (int i = 0; i < steps; ++i) {
      const double a = 2.0 * M_PI * i / steps;
      const Eigen::Matrix3d R =
          axis == 'y' ? rotation_from_rpy(0, 0, a)
          : axis == 'r'
              ? rotation_from_rpy(a, 0, 0)
              : Eigen::Matrix3d(rotation_from_rpy(0, 0, 0.8) * rotation_from_rpy(0, a, 0));
      out.push_back(
          simulate_magnetometer(sim, world, SE3(R, Eigen::Vector3d::Zero()), 0, rng).field_uT);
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
  // 847 readings at 0.1 µT: σ_h ≈ 0.1 µT/√(847/…) ≈ 0.01 µT, far inside both rules.
  EXPECT_GT(fit.hard_iron_sigma_uT, 0.002);
  EXPECT_LT(fit.hard_iron_sigma_uT, 0.03);
  EXPECT_GT(fit.coverage, 50 * kEllipsoidMinCoverage);
  std::printf(
      "ellipsoid fit: %zu readings, |Δh| %.4f µT, |ΔS| %.5f, rms %.4f µT, max %.4f µT, "
      "cond %.1f, σ_h %.4f µT, coverage %.4f\n",
      fit.samples, (fit.hard_iron_uT - sim.hard_iron_uT).norm(),
      (fit.soft_iron - sim.soft_iron).norm(), fit.norm_rms_uT, fit.norm_max_uT, fit.condition,
      fit.hard_iron_sigma_uT, fit.coverage);
}

TEST(EllipsoidFit, UnknownFieldKeepsUnitDeterminant) {
  MagnetometerSimConfig sim;
  sim.noise_uT = 0.0;
  const EllipsoidFit fit = fit_ellipsoid(rotation_sequence(sim, 12), 0.0);
  EXPECT_NEAR(fit.soft_iron.determinant(), 1.0, 1e-9);
  const double det_true = sim.soft_iron.determinant();
  EXPECT_NEAR(fit.field_uT, sim.field_uT * std::cbrt(det_true), 1e-6);
  EXPECT_LT(fit.norm_rms_uT, 1e-8);
  // A negative or NaN field used to be taken for "unknown" without a word.
  EXPECT_THROW(fit_ellipsoid(rotation_sequence(sim, 12), -50.0), InputError);
  // Far from any planet's field: reported as degenerate data (direction coverage -nan) before.
  EXPECT_THROW(fit_ellipsoid(rotation_sequence(sim, 12), 1e-300), InputError);
  EXPECT_THROW(fit_ellipsoid(rotation_sequence(sim, 12), 1e308), InputError);
  EXPECT_THROW(fit_ellipsoid(rotation_sequence(sim, 12), std::nan("")), InputError);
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
  // Two full circles in different planes lie on sphere + t·(plane₁·plane₂) for every t: a yaw
  // spin plus a roll or a pitch spin. The 0.1 µT noise lifts the normal matrix's smallest
  // eigenvalue (condition ~2·10⁵), and h fitted to the noise is off by 3–13 µT with a residual rms
  // equal to the noise; the coverage rule must reject every one.
  for (const std::string axes : {"r", "p"}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const auto readings = spins(sim, axes, 200, seed);
      try {
        const EllipsoidFit f = fit_ellipsoid(readings, sim.field_uT);
        ADD_FAILURE() << "yaw + " << axes << " spin, seed " << seed << ": no InputError; cond "
                      << f.condition << " rms " << f.norm_rms_uT << " |Δh| "
                      << (f.hard_iron_uT - sim.hard_iron_uT).norm() << " σ_h "
                      << f.hard_iron_sigma_uT << " coverage " << f.coverage;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("coverage"), std::string::npos) << e.what();
        if (seed == 1) std::printf("two circles (yaw + %s): %s\n", axes.c_str(), e.what());
      }
    }
  }
}

TEST(EllipsoidFit, AcceptsThreeCirclesWithTheSameNoise) {
  // The same manoeuvre plus a third spin (yaw, roll, pitch) at the same 0.1 µT: accepted, with h
  // to a few hundredths of a µT (σ_h ≈ 0.03 µT over 600 readings).
  const MagnetometerSimConfig sim;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const EllipsoidFit fit = fit_ellipsoid(spins(sim, "rp", 200, seed), sim.field_uT);
    EXPECT_LT((fit.hard_iron_uT - sim.hard_iron_uT).norm(), 0.1) << "seed " << seed;
    EXPECT_LT((fit.soft_iron - sim.soft_iron).norm(), 5e-3) << "seed " << seed;
    EXPECT_GT(fit.coverage, 3 * kEllipsoidMinCoverage) << "seed " << seed;
    if (seed == 1) {
      std::printf("three circles: |Δh| %.4f µT, σ_h %.4f µT, coverage %.4f, cond %.1f\n",
                  (fit.hard_iron_uT - sim.hard_iron_uT).norm(), fit.hard_iron_sigma_uT,
                  fit.coverage, fit.condition);
    }
  }
}

TEST(EllipsoidFit, RejectsAnImpreciseHardIron) {
  // Well spread but few and noisy: 20 random attitudes at 1 µT noise give σ_h ≈ 1 µT, above
  // 0.5 % of F = 0.265 µT (|Δh| is indeed ≈ 1 µT); the same attitudes at 0.1 µT are accepted.
  World world;
  world.finalize();
  MagnetometerSimConfig sim;
  for (const double noise : {1.0, 0.1}) {
    sim.noise_uT = noise;
    std::mt19937_64 rng(21);
    std::normal_distribution<double> q(0.0, 1.0);
    std::vector<Eigen::Vector3d> readings;
    for (int i = 0; i < 20; ++i) {
      const Eigen::Quaterniond qr(q(rng), q(rng), q(rng), q(rng));
      const SE3 T(qr.normalized().toRotationMatrix(), Eigen::Vector3d::Zero());
      readings.push_back(simulate_magnetometer(sim, world, T, 0, rng).field_uT);
    }
    if (noise > 0.5) {
      try {
        const EllipsoidFit f = fit_ellipsoid(readings, sim.field_uT);
        ADD_FAILURE() << "no InputError; σ_h " << f.hard_iron_sigma_uT << " |Δh| "
                      << (f.hard_iron_uT - sim.hard_iron_uT).norm();
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("too uncertain"), std::string::npos) << e.what();
        std::printf("imprecise: %s\n", e.what());
      }
    } else {
      const EllipsoidFit fit = fit_ellipsoid(readings, sim.field_uT);
      EXPECT_LT((fit.hard_iron_uT - sim.hard_iron_uT).norm(), 3 * fit.hard_iron_sigma_uT);
      EXPECT_LT(fit.hard_iron_sigma_uT, kEllipsoidMaxHardIronSigmaOfField * sim.field_uT);
    }
  }
}

}  // namespace
}  // namespace lpvimo

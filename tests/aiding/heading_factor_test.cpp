#include "lpvimo/aiding/heading_factor.hpp"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cost_check.hpp"
#include "lpvimo/aiding/magnetometer_model.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"
#include "mag_test_util.hpp"

namespace lpvimo {
namespace {

struct PoseBlock {
  double x[7];
  PoseBlock(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
    const Eigen::Quaterniond q(R);
    x[0] = p.x(), x[1] = p.y(), x[2] = p.z();
    x[3] = q.x(), x[4] = q.y(), x[5] = q.z(), x[6] = q.w();
  }
};

double evaluate(const ceres::CostFunction& cost, const double* x) {
  double r = 0.0;
  const double* args[1] = {x};
  EXPECT_TRUE(cost.Evaluate(args, &r, nullptr));
  return r;
}

TEST(HeadingFactor, ResidualIsTheYawErrorOverSigma) {
  MagnetometerSimConfig sim;
  const MagnetometerModel model(test::calib_of(sim, SE3()));
  const Eigen::Matrix3d R_true = rotation_from_rpy(0.2, -0.3, 1.0);
  const Eigen::Vector3d B_b = R_true.transpose() * model.field_w();
  const double sigma = 0.05;
  const auto cost = make_heading_factor(B_b, model.reference_azimuth(), sigma);
  EXPECT_NEAR(evaluate(*cost, PoseBlock(R_true, {1, 2, 3}).x), 0.0, 1e-12);
  const Eigen::Matrix3d R_yawed = so3_exp(Eigen::Vector3d(0, 0, 0.1)) * R_true;
  EXPECT_NEAR(evaluate(*cost, PoseBlock(R_yawed, {0, 0, 0}).x), 0.1 / sigma, 1e-9);
  // Agrees with the model's yaw error (opposite sign: the correction).
  EXPECT_NEAR(evaluate(*cost, PoseBlock(R_yawed, {0, 0, 0}).x),
              -model.yaw_error(B_b, R_yawed) / sigma, 1e-9);
}

TEST(HeadingFactor, JacobianMatchesNumericDifferentiation) {
  MagnetometerSimConfig sim;
  const MagnetometerModel model(test::calib_of(sim, SE3()));
  const PoseManifold manifold;
  for (const Eigen::Vector3d& rpy :
       {Eigen::Vector3d(0.2, -0.3, 1.0), Eigen::Vector3d(1.5, 0.1, -2.9),
        Eigen::Vector3d(-0.4, 1.2, 0.3)}) {
    const Eigen::Matrix3d R = rotation_from_rpy(rpy.x(), rpy.y(), rpy.z());
    const Eigen::Vector3d B_b = rotation_from_rpy(0.1, 0.05, 0.3) * R.transpose() * model.field_w();
    const auto cost = make_heading_factor(B_b, model.reference_azimuth(), 0.05);
    PoseBlock x(R, {0.5, -1, 2});
    test::expect_jacobians_match(*cost, {x.x}, {&manifold}, 1e-6);
  }
}

// Disturbances of fixed size in isotropic random directions on a 53 µT field of dip 60° (ENU,
// pointing down): the heading turn they cause has the mean square the σ model predicts from
// the two components the gates see.
TEST(HeadingFactor, DisturbedSigmaMatchesTheHeadingErrorOfIsotropicDisturbances) {
  const double F = 53.0, I = 60.0 * M_PI / 180.0;
  const Eigen::Vector3d B(F * std::cos(I) * std::sin(-0.14), F * std::cos(I) * std::cos(-0.14),
                          -F * std::sin(I));
  auto azimuth = [](const Eigen::Vector3d& v) { return std::atan2(v.y(), v.x()); };
  auto dip = [](const Eigen::Vector3d& v) { return std::atan2(-v.z(), v.head<2>().norm()); };
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double size_uT : {0.5, 2.0, 5.0}) {
    double heading_sq = 0.0, predicted_sq = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d dB = size_uT * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      const Eigen::Vector3d Bd = B + dB;
      const double e = std::remainder(azimuth(Bd) - azimuth(B), 2.0 * M_PI);
      heading_sq += e * e;
      const double s = disturbed_heading_sigma(1e-9, Bd.norm() - F, dip(Bd) - dip(B), F, I, 1.0);
      predicted_sq += s * s;
    }
    EXPECT_NEAR(predicted_sq / heading_sq, 1.0, 0.1) << size_uT << " µT";
  }
  // κ = 0 leaves σ₀; an undisturbed reading keeps σ₀.
  EXPECT_DOUBLE_EQ(disturbed_heading_sigma(0.05, 3.0, 0.1, F, I, 0.0), 0.05);
  EXPECT_DOUBLE_EQ(disturbed_heading_sigma(0.05, 0.0, 0.0, F, I, 1.0), 0.05);
  EXPECT_THROW(disturbed_heading_sigma(0.0, 0.0, 0.0, F, I, 1.0), InputError);
  EXPECT_THROW(disturbed_heading_sigma(0.05, 0.0, 0.0, F, I, -1.0), InputError);
  EXPECT_THROW(disturbed_heading_sigma(0.05, 0.0, 0.0, F, M_PI / 2, 1.0), InputError);
}

TEST(HeadingFactor, RejectsBadInput) {
  EXPECT_THROW(make_heading_factor(Eigen::Vector3d(1, 0, 0), 0.0, 0.0), InputError);
  EXPECT_THROW(make_heading_factor(Eigen::Vector3d::Zero(), 0.0, 0.1), InputError);
}

}  // namespace
}  // namespace lpvimo

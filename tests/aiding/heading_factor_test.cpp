#include "lpvimo/aiding/heading_factor.hpp"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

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

TEST(HeadingFactor, RejectsBadInput) {
  EXPECT_THROW(make_heading_factor(Eigen::Vector3d(1, 0, 0), 0.0, 0.0), InputError);
  EXPECT_THROW(make_heading_factor(Eigen::Vector3d::Zero(), 0.0, 0.1), InputError);
}

}  // namespace
}  // namespace lpvimo

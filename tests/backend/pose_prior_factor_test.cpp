#include "lpvimo/backend/pose_prior_factor.hpp"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include "cost_check.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

TEST(PosePriorFactor, ResidualAndJacobians) {
  const SE3 T_prior(quat_exp(Eigen::Vector3d(0.3, -0.2, 2.0)), Eigen::Vector3d(1, 2, 3));
  Matrix6d info = Matrix6d::Identity();
  info.diagonal() << 100, 100, 400, 1e4, 1e4, 2e3;
  info(0, 4) = info(4, 0) = 30.0;
  const Matrix6d W = sqrt_information_from(info);
  EXPECT_LT((W.transpose() * W - info).norm(), 1e-9 * info.norm());
  const auto cost = make_pose_prior_factor(T_prior, W);

  // At the prior the residual vanishes.
  double x0[7] = {1,
                  2,
                  3,
                  T_prior.quaternion().x(),
                  T_prior.quaternion().y(),
                  T_prior.quaternion().z(),
                  T_prior.quaternion().w()};
  double r[6];
  const double* args[1] = {x0};
  ASSERT_TRUE(cost->Evaluate(args, r, nullptr));
  EXPECT_LT(Eigen::Map<Vector6d>(r).norm(), 1e-12);

  // Away from it, the analytic Jacobian matches numeric differentiation through the manifold.
  const Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(0.5, 0.1, 2.6));
  double x[7] = {1.5, 1.0, 3.2, q.x(), q.y(), q.z(), q.w()};
  const PoseManifold manifold;
  test::expect_jacobians_match(*cost, {x}, {&manifold}, 1e-6);
}

TEST(PosePriorFactor, SqrtInformationOfSingularMatrix) {
  Matrix6d info = Matrix6d::Zero();
  info.diagonal() << 1, 2, 3, 0, 5, 6;  // one direction with no information
  const Matrix6d W = sqrt_information_from(info);
  EXPECT_LT((W.transpose() * W - info).norm(), 1e-12);
}

}  // namespace
}  // namespace lpvimo

// Analytic Jacobians of the registration residuals against central differences.
#include <gtest/gtest.h>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/lidar/registration_residuals.hpp"
#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

// T ⊞ δ = (t + δp, R·Exp(δθ)), docs/conventions.md.
SE3 boxplus(const SE3& T, const Eigen::VectorXd& d) {
  return SE3(T.quaternion() * quat_exp(d.tail<3>()), T.translation() + d.head<3>());
}

const SE3 kPose(rotation_from_rpy(0.3, -0.2, 1.1), Eigen::Vector3d(1.0, -2.0, 0.5));

TEST(RegistrationResiduals, PointToPlaneJacobianMatchesNumeric) {
  const PointToPlaneResidual res{
      {4.0, -1.0, 2.0}, Eigen::Vector3d(0.2, -0.5, 0.8).normalized(), 0.7};
  Eigen::Matrix<double, 1, 6> J;
  const double r = res.evaluate(kPose, &J);
  const Eigen::Vector3d q = kPose * res.p_l;
  EXPECT_NEAR(r, res.n_m.dot(q) + res.d_m, 1e-12);
  const Eigen::MatrixXd Jn = test::numeric_jacobian(
      [&](const Eigen::VectorXd& d) {
        return Eigen::VectorXd::Constant(1, res.evaluate(boxplus(kPose, d)));
      },
      6);
  EXPECT_LT(test::max_relative_error(J, Jn), 1e-6) << J << "\n" << Jn;
}

TEST(RegistrationResiduals, PointToLineJacobianMatchesNumeric) {
  const PointToLineResidual res{
      {-3.0, 2.0, 1.0}, {0.5, 0.5, -1.0}, Eigen::Vector3d(1.0, 0.3, -0.2).normalized()};
  Eigen::Matrix<double, 3, 6> J;
  const Eigen::Vector3d r = res.evaluate(kPose, &J);
  // |r| is the distance of q to the line, and r is orthogonal to the line.
  const Eigen::Vector3d qa = kPose * res.p_l - res.a_m;
  EXPECT_NEAR(r.norm(), qa.cross(res.u_m).norm(), 1e-12);
  EXPECT_NEAR(r.dot(res.u_m), 0.0, 1e-12);
  const Eigen::MatrixXd Jn = test::numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return res.evaluate(boxplus(kPose, d)); },
      6);
  EXPECT_LT(test::max_relative_error(J, Jn), 1e-6) << J << "\n" << Jn;
}

}  // namespace
}  // namespace lpvimo

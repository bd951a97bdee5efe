#include "lpvimo/core/se3.hpp"

#include <gtest/gtest.h>

#include "lpvimo/core/so3.hpp"
#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

Vector6d xi_of(double a, double b, double c, double d, double e, double f) {
  Vector6d xi;
  xi << a, b, c, d, e, f;
  return xi;
}

TEST(Se3, ExpLogRoundTrip) {
  for (const Vector6d& xi :
       {xi_of(0, 0, 0, 0, 0, 0), xi_of(1, -2, 3, 1e-10, 0, 0),
        xi_of(0.5, 0.1, -0.3, 0.2, -0.4, 0.9), xi_of(-4, 2, 1, 0, 0, M_PI - 1e-4)}) {
    EXPECT_LT((SE3::exp(xi).log() - xi).norm(), 1e-9) << xi.transpose();
  }
}

TEST(Se3, ExpIsTheMatrixExponential) {
  // exp of the 4×4 twist [[φ]×, ρ; 0, 0] by a long Taylor series, independent of our formulas.
  const Vector6d xi = xi_of(0.7, -0.3, 1.1, 0.4, 0.5, -0.8);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.topLeftCorner<3, 3>() = skew(xi.tail<3>());
  A.topRightCorner<3, 1>() = xi.head<3>();
  Eigen::Matrix4d term = Eigen::Matrix4d::Identity(), sum = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 40; ++k) {
    term = term * A / k;
    sum += term;
  }
  EXPECT_LT((SE3::exp(xi).matrix() - sum).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Se3, ComposeInverseAndAct) {
  const SE3 a = SE3::exp(xi_of(1, 2, 3, 0.1, 0.2, 0.3));
  const SE3 b = SE3::exp(xi_of(-1, 0.5, 2, -0.3, 0.1, 0.6));
  const Eigen::Vector3d p(0.3, -0.2, 5.0);
  EXPECT_TRUE(((a * b) * p).isApprox(a * (b * p), 1e-12));
  EXPECT_TRUE((a * a.inverse()).matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12));
  EXPECT_TRUE((a * b).matrix().isApprox(a.matrix() * b.matrix(), 1e-12));
  EXPECT_TRUE(SE3::from_matrix(a.matrix()).matrix().isApprox(a.matrix(), 1e-12));
}

TEST(Se3, AdjointMovesTwistsAcross) {
  const SE3 T = SE3::exp(xi_of(1, 2, 3, 0.1, 0.2, 0.3));
  const Vector6d xi = xi_of(0.2, -0.1, 0.4, 0.3, -0.2, 0.1);
  const SE3 lhs = T * SE3::exp(xi) * T.inverse();
  const SE3 rhs = SE3::exp(T.adjoint() * xi);
  EXPECT_TRUE(lhs.matrix().isApprox(rhs.matrix(), 1e-12));
}

}  // namespace
}  // namespace lpvimo

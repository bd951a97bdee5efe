#include "lpvimo/core/so3.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

// Rotation vectors spanning tiny angles (Taylor branches), ordinary ones and angles near π.
std::vector<Eigen::Vector3d> sample_rotation_vectors() {
  std::vector<Eigen::Vector3d> out;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double angle : {0.0, 1e-12, 1e-9, 1e-6, 9e-5, 1.1e-4, 1e-3, 0.1, 1.0, 2.0, 3.0, M_PI - 1e-3,
                       M_PI - 1e-6, M_PI - 1e-9}) {
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d axis(n(rng), n(rng), n(rng));
      out.push_back(angle * axis.normalized());
    }
  }
  return out;
}

TEST(So3, SkewMatchesCrossProductAndVeeInvertsIt) {
  const Eigen::Vector3d a(0.3, -1.2, 2.5), b(-0.7, 0.4, 1.1);
  EXPECT_TRUE((skew(a) * b).isApprox(a.cross(b), 1e-15));
  EXPECT_TRUE(vee(skew(a)).isApprox(a, 1e-15));
}

TEST(So3, ExpMatchesAngleAxis) {
  for (const auto& phi : sample_rotation_vectors()) {
    const double theta = phi.norm();
    const Eigen::Matrix3d expected = theta > 0
                                         ? Eigen::AngleAxisd(theta, phi / theta).toRotationMatrix()
                                         : Eigen::Matrix3d::Identity();
    EXPECT_LT((so3_exp(phi) - expected).cwiseAbs().maxCoeff(), 1e-14) << phi.transpose();
    EXPECT_LT((quat_exp(phi).toRotationMatrix() - expected).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(So3, LogInvertsExpNearZeroAndNearPi) {
  for (const auto& phi : sample_rotation_vectors()) {
    const Eigen::Vector3d back = so3_log(so3_exp(phi));
    // Near π the angle is well conditioned but the axis only to ~sqrt(eps)/(π−θ) of the matrix
    // input; compare rotations in that regime and vectors elsewhere.
    if (phi.norm() < 3.0) {
      EXPECT_LT((back - phi).norm(), 1e-12 * std::max(1.0, phi.norm())) << phi.transpose();
    }
    EXPECT_LT((so3_exp(back) - so3_exp(phi)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE(back.norm(), M_PI + 1e-12);
    const Eigen::Vector3d back_q = quat_log(quat_exp(phi));
    EXPECT_LT((back_q - phi).norm(), 1e-9 * std::max(1.0, phi.norm())) << phi.transpose();
  }
}

TEST(So3, LogOfExactPiRotationHasAnglePi) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d phi = so3_log(R);
  EXPECT_NEAR(phi.norm(), M_PI, 1e-12);
  EXPECT_NEAR(std::abs(phi.y()), M_PI, 1e-12);
}

// The small-angle branch of quat_log (s = |q.vec| = sin(θ/2) below 1e-4) against the exact
// θ/s·v = 2·atan2(s, w)/s·v. Its series is θ/s = (2/w)·(1 − s²/(3w²)) + O(s⁴): a wrong s² term
// shows as a relative error ~s² ≈ 1e-8 just below the threshold, far above the 1e-14 tolerance.
TEST(So3, QuaternionLogSmallAngleBranchMatchesExactFormula) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const double s : {2e-5, 5e-5, 8e-5, 9.5e-5, 9.99e-5}) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Vector3d xyz = s * axis;
      const Eigen::Quaterniond q =
          Eigen::Quaterniond(std::sqrt(1.0 - s * s), xyz.x(), xyz.y(), xyz.z()).normalized();
      const double s_q = q.vec().norm();
      ASSERT_LT(s_q, 1e-4);  // the branch under test
      const Eigen::Vector3d exact = (2.0 * std::atan2(s_q, q.w()) / s_q) * q.vec();
      EXPECT_LT((quat_log(q) - exact).norm(), 1e-14 * exact.norm()) << "s = " << s;
    }
  }
}

TEST(So3, QuaternionLogIgnoresSign) {
  const Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(0.2, -0.5, 0.9));
  Eigen::Quaterniond minus_q;
  minus_q.coeffs() = -q.coeffs();
  EXPECT_TRUE(quat_log(q).isApprox(quat_log(minus_q), 1e-14));
}

// Exp(φ + δ) ≈ Exp(φ)·Exp(J_r δ): compare J_r with d Log(Exp(φ)ᵀ·Exp(φ + δ))/dδ.
TEST(So3, RightJacobianMatchesNumericDerivative) {
  for (const auto& phi : sample_rotation_vectors()) {
    if (phi.norm() > 3.0) continue;  // J_r⁻¹ is singular at θ = 2π, and Log wraps at π
    const Eigen::Matrix3d R = so3_exp(phi);
    const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return so3_log(R.transpose() * so3_exp(phi + Eigen::Vector3d(d)));
    };
    const Eigen::MatrixXd Jn = test::numeric_jacobian(f, 3);
    EXPECT_LT(test::max_relative_error(so3_right_jacobian(phi), Jn), 1e-8) << phi.transpose();
    const auto g = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return so3_log(so3_exp(phi + Eigen::Vector3d(d)) * R.transpose());
    };
    EXPECT_LT(test::max_relative_error(so3_left_jacobian(phi), test::numeric_jacobian(g, 3)), 1e-8);
  }
}

// Log(Exp(φ)·Exp(δ)) ≈ φ + J_r⁻¹ δ.
TEST(So3, InverseRightJacobianMatchesNumericDerivative) {
  for (const auto& phi : sample_rotation_vectors()) {
    if (phi.norm() > 3.0) continue;
    const Eigen::Matrix3d R = so3_exp(phi);
    const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return so3_log(R * so3_exp(Eigen::Vector3d(d)));
    };
    EXPECT_LT(test::max_relative_error(so3_right_jacobian_inv(phi), test::numeric_jacobian(f, 3)),
              1e-7)
        << phi.transpose();
    EXPECT_LT((so3_right_jacobian_inv(phi) * so3_right_jacobian(phi) - Eigen::Matrix3d::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    EXPECT_LT((so3_left_jacobian_inv(phi) * so3_left_jacobian(phi) - Eigen::Matrix3d::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
  }
}

TEST(So3, OrthonormalizeReturnsNearestRotation) {
  const Eigen::Matrix3d R = so3_exp(Eigen::Vector3d(0.4, -0.2, 1.3));
  Eigen::Matrix3d noisy = R;
  noisy(0, 1) += 1e-6;
  noisy(2, 2) -= 2e-6;
  const Eigen::Matrix3d Rn = orthonormalize(noisy);
  EXPECT_LT((Rn * Rn.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(Rn.determinant(), 1.0, 1e-14);
  EXPECT_LT((Rn - R).norm(), 3e-6);
}

TEST(So3, RpyAndYaw) {
  const Eigen::Matrix3d R = rotation_from_rpy(0.1, -0.2, 2.5);
  const Eigen::Matrix3d expected = so3_exp(Eigen::Vector3d(0, 0, 2.5)) *
                                   so3_exp(Eigen::Vector3d(0, -0.2, 0)) *
                                   so3_exp(Eigen::Vector3d(0.1, 0, 0));
  EXPECT_TRUE(R.isApprox(expected, 1e-14));
  EXPECT_NEAR(yaw_of(rotation_from_rpy(0.0, 0.0, -3.0)), -3.0, 1e-14);
  EXPECT_NEAR(yaw_of(R), 2.5, 1e-14);  // yaw of Rz·Ry·Rx is the Rz angle for |pitch| < π/2
}

TEST(So3, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-3.5), 2.0 * M_PI - 3.5, 1e-12);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-15);
}

}  // namespace
}  // namespace lpvimo

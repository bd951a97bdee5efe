#include "lpvimo/backend/state_propagation_covariance.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "lpvimo/core/so3.hpp"
#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

TEST(StatePropagationCovariance, PredictionJacobianMatchesNumeric) {
  PreintegrationParams params;
  NavState x;
  x.t_ns = 0;
  x.q_w_b = quat_exp(Eigen::Vector3d(0.1, -0.3, 0.7));
  x.p_w_b = {1, 2, 3};
  x.v_w = {0.5, -0.2, 0.1};
  x.b_a = {0.02, -0.01, 0.03};
  x.b_g = {0.001, 0.002, -0.001};
  ImuPreintegration pim(params, x.b_a, x.b_g);
  for (int k = 0; k <= 60; ++k) {
    ImuSample s;
    s.t_ns = k * 5'000'000LL;
    s.acc_mps2 = Eigen::Vector3d(0.3 * std::sin(0.1 * k), 0.2, 9.81 + 0.1 * std::cos(0.2 * k));
    s.gyro_radps = Eigen::Vector3d(0.2, -0.1 * std::cos(0.1 * k), 0.4);
    pim.add(s);
  }
  // The preintegration stays linearized at x's biases; bias perturbations enter through the
  // first-order correction, exactly as prediction_jacobian() models them.
  const NavState y0 = pim.predict(x);
  const auto f = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
    return NavState::boxminus(pim.predict(x.boxplus(Vector15d(d))), y0);
  };
  const Eigen::MatrixXd Jn = test::numeric_jacobian(f, 15, 1e-6);
  EXPECT_LT(test::max_relative_error(prediction_jacobian(x, pim), Jn), 1e-6);

  // The propagated covariance grows and stays symmetric positive definite.
  const Matrix15d P0 = 1e-4 * Matrix15d::Identity();
  const Matrix15d P1 = propagate_covariance(x, P0, pim);
  EXPECT_LT((P1 - P1.transpose()).norm(), 1e-15);
  EXPECT_GT(P1.trace(), P0.trace());
  Eigen::SelfAdjointEigenSolver<Matrix15d> es(P1);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace lpvimo

#include "lpvimo/imu/imu_factor.hpp"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <memory>

#include "imu_test_util.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"
#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

// The 8 parameter blocks of a state pair, laid out as Ceres sees them.
struct Blocks {
  double pose_i[7], v_i[3], ba_i[3], bg_i[3], pose_j[7], v_j[3], ba_j[3], bg_j[3];
  std::vector<double*> ptrs() { return {pose_i, v_i, ba_i, bg_i, pose_j, v_j, ba_j, bg_j}; }
};

void write_state(const NavState& s, double* pose, double* v, double* ba, double* bg) {
  for (int k = 0; k < 3; ++k) {
    pose[k] = s.p_w_b[k];
    v[k] = s.v_w[k];
    ba[k] = s.b_a[k];
    bg[k] = s.b_g[k];
  }
  for (int k = 0; k < 4; ++k) pose[3 + k] = s.q_w_b.coeffs()[k];
}

class ImuFactorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    traj_ = std::make_unique<SmoothRandomTrajectory>(test::lively_trajectory(2.0, 21));
    ImuSimulatorConfig sc;
    sc.seed = 5;
    imu_ = ImuSimulator(sc).simulate(*traj_);
  }
  std::unique_ptr<SmoothRandomTrajectory> traj_;
  SimulatedImu imu_;
  PreintegrationParams params_;
};

TEST_F(ImuFactorTest, AnalyticJacobiansMatchNumericThroughManifolds) {
  const ImuPreintegration pim =
      test::preintegrate(params_, imu_.noisy, 0, 200, {0.05, -0.02, 0.1}, {0.01, 0.0, -0.01});
  std::unique_ptr<ceres::CostFunction> factor(create_imu_factor(pim));
  // States away from the truth and biases away from the linearisation point, so every term of
  // the Jacobians (including J_r⁻¹ and the bias-rotation term) is exercised.
  Vector15d di, dj;
  di << 0.1, -0.2, 0.05, 0.1, -0.2, 0.3, 0.2, 0.1, -0.1, 0.03, 0.02, -0.04, 0.02, -0.03, 0.01;
  dj << -0.1, 0.3, 0.1, -0.2, 0.1, 0.25, -0.1, 0.2, 0.3, -0.02, 0.01, 0.05, -0.01, 0.02, 0.03;
  Blocks b;
  write_state(test::true_state(*traj_, imu_, 0).boxplus(di), b.pose_i, b.v_i, b.ba_i, b.bg_i);
  write_state(test::true_state(*traj_, imu_, 200).boxplus(dj), b.pose_j, b.v_j, b.ba_j, b.bg_j);
  const std::vector<double*> x = b.ptrs();
  const int sizes[8] = {7, 3, 3, 3, 7, 3, 3, 3};

  std::vector<std::vector<double>> jac_storage(8);
  std::vector<double*> jac(8);
  for (int k = 0; k < 8; ++k) {
    jac_storage[k].resize(15 * sizes[k]);
    jac[k] = jac_storage[k].data();
  }
  Vector15d r0;
  ASSERT_TRUE(factor->Evaluate(x.data(), r0.data(), jac.data()));
  ASSERT_TRUE(r0.allFinite());
  EXPECT_GT(r0.norm(), 1.0);

  const PoseManifold manifold;
  for (int k = 0; k < 8; ++k) {
    const int n = sizes[k] == 7 ? 6 : 3;
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        J_amb(jac[k], 15, sizes[k]);
    Eigen::MatrixXd J_analytic;
    if (sizes[k] == 7) {
      Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
      manifold.PlusJacobian(x[k], P.data());
      J_analytic = J_amb * P;
    } else {
      J_analytic = J_amb;
    }
    auto f = [&](const Eigen::VectorXd& delta) {
      std::vector<double> perturbed(sizes[k]);
      if (sizes[k] == 7) {
        manifold.Plus(x[k], delta.data(), perturbed.data());
      } else {
        for (int i = 0; i < 3; ++i) perturbed[i] = x[k][i] + delta(i);
      }
      std::vector<double*> xp = x;
      xp[k] = perturbed.data();
      Vector15d r;
      factor->Evaluate(xp.data(), r.data(), nullptr);
      return Eigen::VectorXd(r);
    };
    const Eigen::MatrixXd J_numeric = test::numeric_jacobian(f, n, 1e-6);
    const double scale = std::max(1.0, J_numeric.cwiseAbs().maxCoeff());
    EXPECT_LT((J_analytic - J_numeric).cwiseAbs().maxCoeff() / scale, 1e-6) << "block " << k;
  }
}

TEST_F(ImuFactorTest, ResidualVanishesAtTruthWithoutNoise) {
  const ImuPreintegration pim =
      test::preintegrate(params_, imu_.ideal, 0, 200, {0, 0, 0}, {0, 0, 0});
  const Vector15d r =
      imu_residual(pim, traj_->state_at(imu_.ideal[0].t_ns), traj_->state_at(imu_.ideal[200].t_ns));
  EXPECT_LT(r.segment<3>(0).norm(), 5e-4);
  EXPECT_LT(r.segment<3>(3).norm(), 1e-4);  // midpoint-rule error at 200 Hz (preintegration_test)
  EXPECT_LT(r.segment<3>(6).norm(), 1e-3);
  EXPECT_EQ(r.tail<6>().norm(), 0.0);
}

// A solver run: with state i fixed and j started far off, the factor pulls j to the prediction.
TEST_F(ImuFactorTest, SolverRecoversPredictedState) {
  const ImuPreintegration pim =
      test::preintegrate(params_, imu_.noisy, 0, 200, {0, 0, 0}, {0, 0, 0});
  const NavState si = test::true_state(*traj_, imu_, 0);
  const NavState expected = pim.predict(si);
  Vector15d dj;
  dj << 0.5, -0.3, 0.2, 0.3, -0.2, 0.4, 0.3, 0.2, -0.2, 0.02, 0.02, -0.02, 0.01, -0.01, 0.01;
  Blocks b;
  write_state(si, b.pose_i, b.v_i, b.ba_i, b.bg_i);
  write_state(expected.boxplus(dj), b.pose_j, b.v_j, b.ba_j, b.bg_j);
  ceres::Problem problem;
  const std::vector<double*> x = b.ptrs();
  problem.AddResidualBlock(create_imu_factor(pim), nullptr, x);
  problem.SetManifold(b.pose_i, new PoseManifold);
  problem.SetManifold(b.pose_j, new PoseManifold);
  for (int k : {0, 1, 2, 3}) problem.SetParameterBlockConstant(x[k]);
  ceres::Solver::Options opt;
  opt.max_num_iterations = 20;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_LT((Eigen::Map<Eigen::Vector3d>(b.pose_j) - expected.p_w_b).norm(), 1e-8);
  EXPECT_LT((Eigen::Map<Eigen::Vector3d>(b.v_j) - expected.v_w).norm(), 1e-8);
  const Eigen::Quaterniond q_j(Eigen::Map<Eigen::Quaterniond>(b.pose_j + 3));
  EXPECT_LT(quat_log(expected.q_w_b.conjugate() * q_j).norm(), 1e-8);
}

TEST_F(ImuFactorTest, GuardsZeroCovarianceLongGapsAndEmptyIntervals) {
  PreintegrationParams zero = params_;
  zero.noise = zero.noise.scaled(0.0);
  const ImuPreintegration pim = test::preintegrate(zero, imu_.noisy, 0, 50, {0, 0, 0}, {0, 0, 0});
  const Matrix15d L = imu_sqrt_information(pim);
  EXPECT_TRUE(L.allFinite());
  EXPECT_NEAR((L.transpose() * L).diagonal().maxCoeff(), 1.0 / zero.min_variance,
              1e-3 / zero.min_variance);
  std::unique_ptr<ceres::CostFunction> f(create_imu_factor(pim));
  EXPECT_NE(f, nullptr);

  PreintegrationParams short_max = params_;
  short_max.max_interval_s = 0.5;
  const ImuPreintegration longer =
      test::preintegrate(short_max, imu_.noisy, 0, 150, {0, 0, 0}, {0, 0, 0});
  EXPECT_THROW(create_imu_factor(longer), InputError);
  const ImuPreintegration empty(params_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_THROW(create_imu_factor(empty), InputError);
}

}  // namespace
}  // namespace lpvimo

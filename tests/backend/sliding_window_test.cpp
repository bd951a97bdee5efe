#include "lpvimo/backend/sliding_window.hpp"

#include <ceres/normal_prior.h>
#include <ceres/sized_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "lpvimo/backend/pose_prior_factor.hpp"
#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

// A chain of states whose velocities are linked by noisy differences and observed directly,
// poses held by unary priors. The velocity part is linear-Gaussian, so a window of 3 that
// marginalizes as it slides must give the newest velocity exactly as a batch over all states.
TEST(SlidingWindow, SlidingMatchesBatchOnLinearChain) {
  constexpr int kStates = 12;
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector3d> z_v(kStates), z_dv(kStates);
  for (int i = 0; i < kStates; ++i) {
    z_v[i] = Eigen::Vector3d(n(rng), n(rng), n(rng));
    z_dv[i] = Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  const Eigen::Matrix3d W_v = 0.5 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d W_dv = 3.0 * Eigen::Matrix3d::Identity();
  // v_j − v_i − z as a NormalPrior on the 6-vector [v_i; v_j] is not available, so use a
  // tiny linear cost: r = W·(v_j − v_i − z).
  struct DeltaCost final : public ceres::SizedCostFunction<3, 3, 3> {
    Eigen::Vector3d z;
    Eigen::Matrix3d W;
    DeltaCost(Eigen::Vector3d z_, Eigen::Matrix3d W_) : z(z_), W(W_) {}
    bool Evaluate(double const* const* x, double* r, double** J) const override {
      Eigen::Map<Eigen::Vector3d> res(r);
      res = W * (Eigen::Vector3d(x[1]) - Eigen::Vector3d(x[0]) - z);
      using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
      if (J && J[0]) Eigen::Map<Mat3>{J[0]} = -W;
      if (J && J[1]) Eigen::Map<Mat3>{J[1]} = W;
      return true;
    }
  };
  const auto add_all = [&](SlidingWindow& w, int i) {
    NavState s;
    s.t_ns = (i + 1) * 100'000'000LL;
    WindowState& st = w.push(s);
    w.add_factor(
        {make_pose_prior_factor(SE3(), 10.0 * Matrix6d::Identity()), nullptr, {st.pose.data()}});
    w.add_factor({std::make_shared<ceres::NormalPrior>(W_v, z_v[i]), nullptr, {st.v_w.data()}});
    w.add_factor(
        {std::make_shared<ceres::NormalPrior>(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
         nullptr,
         {st.b_a.data()}});
    w.add_factor(
        {std::make_shared<ceres::NormalPrior>(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
         nullptr,
         {st.b_g.data()}});
    if (w.size() > 1) {
      WindowState& prev = w.state(w.size() - 2);
      w.add_factor(
          {std::make_shared<DeltaCost>(z_dv[i], W_dv), nullptr, {prev.v_w.data(), st.v_w.data()}});
    }
  };

  SlidingWindow::Options opts;
  opts.max_iterations = 50;
  opts.function_tolerance = 1e-15;  // converge fully: the comparison is exact
  SlidingWindow batch(opts), window(opts);
  for (int i = 0; i < kStates; ++i) {
    add_all(batch, i);
    add_all(window, i);
    window.optimize();
    if (window.size() > 3) window.marginalize_oldest();
  }
  EXPECT_EQ(window.size(), 3u);
  EXPECT_TRUE(window.has_prior());
  const SolveReport rb = batch.optimize();
  const SolveReport rw = window.optimize();
  ASSERT_TRUE(rb.usable);
  ASSERT_TRUE(rw.usable);
  const Eigen::Vector3d vb(batch.newest().v_w.data()), vw(window.newest().v_w.data());
  EXPECT_LT((vb - vw).norm(), 1e-7) << vb.transpose() << " vs " << vw.transpose();

  // The newest covariance agrees too (velocity block).
  const auto Pb = batch.newest_covariance();
  const auto Pw = window.newest_covariance();
  EXPECT_LT((Pb.block<3, 3>(6, 6) - Pw.block<3, 3>(6, 6)).norm(), 1e-7);
  // And it is the inverse of the information one would expect to be at least the direct
  // measurement's: variance ≤ 1/0.25.
  EXPECT_LT(Pw(6, 6), 4.0);
}

TEST(SlidingWindow, RejectsForeignBlocksAndNonIncreasingStamps) {
  SlidingWindow w(SlidingWindow::Options{});
  NavState s;
  s.t_ns = 10;
  w.push(s);
  EXPECT_THROW(w.push(s), InputError);
  double foreign[3] = {0, 0, 0};
  EXPECT_THROW(w.add_factor({std::make_shared<ceres::NormalPrior>(Eigen::Matrix3d::Identity(),
                                                                  Eigen::Vector3d::Zero()),
                             nullptr,
                             {foreign}}),
               Error);
}

}  // namespace
}  // namespace lpvimo

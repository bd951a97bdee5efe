#include "lpvimo/backend/sliding_window.hpp"

#include <ceres/normal_prior.h>
#include <ceres/sized_cost_function.h>
#include <gtest/gtest.h>

#include <random>

#include "lpvimo/backend/pose_prior_factor.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

// A chain of states whose velocities are linked by noisy differences and observed directly,
// poses held by unary priors. The velocity part is linear-Gaussian, so a window of 3 that
// marginalizes as it slides must give the newest velocity exactly as a batch over all states.
// r = W·(x_j − x_i − z) on two 3-vectors.
struct LinearDelta final : public ceres::SizedCostFunction<3, 3, 3> {
  Eigen::Vector3d z;
  Eigen::Matrix3d W;
  LinearDelta(Eigen::Vector3d z_, Eigen::Matrix3d W_) : z(z_), W(W_) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Map<Eigen::Vector3d> res(r);
    res = W * (Eigen::Vector3d(x[1]) - Eigen::Vector3d(x[0]) - z);
    using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    if (J && J[0]) Eigen::Map<Mat3>{J[0]} = -W;
    if (J && J[1]) Eigen::Map<Mat3>{J[1]} = W;
    return true;
  }
};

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
  // tiny linear cost (LinearDelta).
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
      w.add_factor({std::make_shared<LinearDelta>(z_dv[i], W_dv),
                    nullptr,
                    {prev.v_w.data(), st.v_w.data()}});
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

// The report counts the iterations made, not Ceres' iteration 0 (the evaluation at the start):
// it said max_iterations + 1 for a solve cut off by the bound.
TEST(SlidingWindow, TheReportCountsTheIterationsMadeWithinTheBound) {
  for (const int max_iterations : {1, 2}) {
    SlidingWindow::Options opts;
    opts.max_iterations = max_iterations;
    opts.function_tolerance = 1e-15;
    SlidingWindow w(opts);
    NavState s;
    s.t_ns = 100'000'000LL;
    WindowState& st = w.push(s);
    // A pose far from its prior's mean: the rotation makes it nonlinear, not solved in one step.
    w.add_factor({make_pose_prior_factor(SE3(so3_exp(Eigen::Vector3d(2.5, -1.0, 0.5)),
                                             Eigen::Vector3d(3.0, 1.0, -2.0)),
                                         Matrix6d::Identity()),
                  nullptr,
                  {st.pose.data()}});
    const SolveReport r = w.optimize();
    ASSERT_TRUE(r.usable) << r.message;
    EXPECT_GE(r.iterations, 1);
    EXPECT_LE(r.iterations, max_iterations);
  }
}

// shift_velocity moves every state by a velocity error common to the history, the prior's
// mean with them: a window whose factors are kinematic (p_j − p_i − v_i·Δt, v_j − v_i) and its
// prior keep their cost exactly; the same shift without the prior's mean costs more.
TEST(SlidingWindow, AVelocityShiftMovesThePriorsMeanWithTheStates) {
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  struct Kinematic final : public ceres::SizedCostFunction<6, 7, 3, 7, 3> {
    double dt_s;
    Eigen::Matrix<double, 6, 1> z;
    Kinematic(double dt, const Eigen::Matrix<double, 6, 1>& z_) : dt_s(dt), z(z_) {}
    bool Evaluate(double const* const* x, double* r, double** J) const override {
      const Eigen::Vector3d p_i(x[0]), v_i(x[1]), p_j(x[2]), v_j(x[3]);
      Eigen::Map<Eigen::Matrix<double, 6, 1>> res(r);
      res.head<3>() = p_j - p_i - v_i * dt_s - z.head<3>();
      res.tail<3>() = v_j - v_i - z.tail<3>();
      if (!J) return true;
      const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
      for (int b = 0; b < 4; ++b) {
        if (!J[b]) continue;
        const int cols = (b % 2 == 0) ? 7 : 3;
        Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> Jb(J[b], 6, cols);
        Jb.setZero();
        if (b == 0) Jb.block<3, 3>(0, 0) = -I;
        if (b == 1) Jb.block<3, 3>(0, 0) = -dt_s * I, Jb.block<3, 3>(3, 0) = -I;
        if (b == 2) Jb.block<3, 3>(0, 0) = I;
        if (b == 3) Jb.block<3, 3>(3, 0) = I;
      }
      return true;
    }
  };
  SlidingWindow::Options opts;
  opts.max_iterations = 50;
  opts.function_tolerance = 1e-15;
  SlidingWindow w(opts);
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0.0, 0.1);
  for (int i = 0; i < 6; ++i) {
    NavState s;
    s.t_ns = (i + 1) * 200'000'000LL;
    WindowState& st = w.push(s);
    for (double* b : {st.b_a.data(), st.b_g.data()}) {
      w.add_factor({std::make_shared<ceres::NormalPrior>(Eigen::Matrix3d::Identity(),
                                                         Eigen::Vector3d::Zero()),
                    nullptr,
                    {b}});
    }
    if (i == 0) {
      w.add_factor(
          {make_pose_prior_factor(SE3(), 10.0 * Matrix6d::Identity()), nullptr, {st.pose.data()}});
      w.add_factor({std::make_shared<ceres::NormalPrior>(RowMat3::Identity() * 2.0,
                                                         Eigen::Vector3d(1.0, 0.2, 0.0)),
                    nullptr,
                    {st.v_w.data()}});
    } else {
      WindowState& prev = w.state(w.size() - 2);
      Eigen::Matrix<double, 6, 1> z;
      for (int k = 0; k < 6; ++k) z[k] = n(rng);
      w.add_factor({std::make_shared<Kinematic>(0.2, z),
                    nullptr,
                    {prev.pose.data(), prev.v_w.data(), st.pose.data(), st.v_w.data()}});
    }
    ASSERT_TRUE(w.optimize().usable);
    if (w.size() > 3) w.marginalize_oldest();
  }
  ASSERT_TRUE(w.has_prior());
  const double cost = w.optimize().final_cost;
  const Eigen::Vector3d dv(0.4, -0.3, 0.1);
  const Eigen::Vector3d v_before(w.newest().v_w.data()), p_before(w.newest().pose.data());
  const Eigen::Vector3d p_oldest(w.state(0).pose.data());
  w.shift_velocity(dv);
  EXPECT_LT((Eigen::Vector3d(w.newest().v_w.data()) - v_before - dv).norm(), 1e-12);
  EXPECT_LT((Eigen::Vector3d(w.newest().pose.data()) - p_before - dv * 0.4).norm(), 1e-12);
  EXPECT_LT((Eigen::Vector3d(w.state(0).pose.data()) - p_oldest).norm(), 1e-12);
  EXPECT_NEAR(w.optimize().initial_cost, cost, 1e-9 * (1.0 + cost));
  // The same shift of the states alone: the prior sees it.
  for (std::size_t i = 0; i < w.size(); ++i) {
    WindowState& s = w.state(i);
    for (int a = 0; a < 3; ++a) {
      s.v_w[a] += dv[a];
      s.pose[a] += dv[a] * 0.2 * static_cast<double>(i);
    }
  }
  EXPECT_GT(w.optimize().initial_cost, cost + 0.01);
}

// States A, B, C: priors on A, a velocity link A–C, priors on B (and, with `link_b_to_c`, an
// accelerometer-bias link B–C). Marginalizing A leaves a prior on C that B's factors do not
// touch; marginalizing B must keep it (it used to be replaced by B's marginal alone: without
// the link, that one was empty and marginalize() aborted on a 0×0 matrix; with it, C's
// velocity information from A was silently lost, leaving only C's weak own measurement).
// Everything is linear, so C's covariance must equal the batch's over all three states.
void expect_prior_survives_unrelated_marginalization(bool link_b_to_c) {
  SlidingWindow::Options opts;
  opts.max_iterations = 50;
  opts.function_tolerance = 1e-15;
  SlidingWindow batch(opts), window(opts);
  const auto unary = [](double* b, double w, const Eigen::Vector3d& z) {
    return Factor{
        std::make_shared<ceres::NormalPrior>(w * Eigen::Matrix3d::Identity(), z), nullptr, {b}};
  };
  for (SlidingWindow* w : {&batch, &window}) {
    WindowState* st[3];
    for (int i = 0; i < 3; ++i) {
      NavState s;
      s.t_ns = (i + 1) * 100'000'000LL;
      st[i] = &w->push(s);
      w->add_factor({make_pose_prior_factor(SE3(), (2.0 + i) * Matrix6d::Identity()),
                     nullptr,
                     {st[i]->pose.data()}});
      w->add_factor(unary(st[i]->b_a.data(), 1.0 + i, Eigen::Vector3d(0.1, 0.2, 0.3 * i)));
      w->add_factor(unary(st[i]->b_g.data(), 3.0, Eigen::Vector3d::Zero()));
      // C's velocity is measured weakly, the rest of its information comes through A.
      w->add_factor(unary(st[i]->v_w.data(), i < 2 ? 0.5 + i : 0.3, Eigen::Vector3d(1.0, -i, 0.5)));
    }
    w->add_factor({std::make_shared<LinearDelta>(Eigen::Vector3d(0.2, 0.1, -0.3),
                                                 Eigen::Vector3d(4.0, 2.0, 1.0).asDiagonal()),
                   nullptr,
                   {st[0]->v_w.data(), st[2]->v_w.data()}});
    if (link_b_to_c) {
      w->add_factor({std::make_shared<LinearDelta>(Eigen::Vector3d(0.01, 0.0, -0.02),
                                                   5.0 * Eigen::Matrix3d::Identity()),
                     nullptr,
                     {st[1]->b_a.data(), st[2]->b_a.data()}});
    }
  }
  ASSERT_TRUE(window.optimize().usable);
  window.marginalize_oldest();  // A: a prior on C's velocity
  ASSERT_TRUE(window.has_prior());
  ASSERT_TRUE(window.optimize().usable);
  window.marginalize_oldest();  // B: touches nothing of that prior
  ASSERT_EQ(window.size(), 1u);
  ASSERT_TRUE(window.has_prior());
  ASSERT_TRUE(batch.optimize().usable);
  ASSERT_TRUE(window.optimize().usable);
  const auto Pb = batch.newest_covariance();
  const auto Pw = window.newest_covariance();
  EXPECT_LT((Pw - Pb).cwiseAbs().maxCoeff(), 1e-9 * Pb.cwiseAbs().maxCoeff())
      << "velocity block, window:\n"
      << Pw.block<3, 3>(6, 6) << "\nbatch:\n"
      << Pb.block<3, 3>(6, 6);
  // And the same minimiser: C's velocity is where A's measurement and the link put it.
  const Eigen::Vector3d vb(batch.newest().v_w.data()), vw(window.newest().v_w.data());
  EXPECT_LT((vb - vw).norm(), 1e-7) << vb.transpose() << " vs " << vw.transpose();
}

TEST(SlidingWindow, MarginalizingAStateConnectedToNothingKeptKeepsThePrior) {
  expect_prior_survives_unrelated_marginalization(false);
}

TEST(SlidingWindow, MarginalizingAStateKeepsAPriorItDoesNotTouch) {
  expect_prior_survives_unrelated_marginalization(true);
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

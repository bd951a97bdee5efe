#include "lpvimo/backend/marginalization.hpp"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <random>

#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/so3.hpp"
#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

// r = Σ_i A_i·x_i − c: a linear Gaussian factor on any number of Euclidean blocks.
class LinearCost final : public ceres::CostFunction {
 public:
  LinearCost(std::vector<Eigen::MatrixXd> A, Eigen::VectorXd c)
      : A_(std::move(A)), c_(std::move(c)) {
    set_num_residuals(static_cast<int>(c_.size()));
    for (const auto& a : A_) mutable_parameter_block_sizes()->push_back(static_cast<int>(a.cols()));
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Map<Eigen::VectorXd> res(r, c_.size());
    res = -c_;
    for (size_t i = 0; i < A_.size(); ++i) {
      res += A_[i] * Eigen::Map<const Eigen::VectorXd>(x[i], A_[i].cols());
      if (J && J[i]) {
        Eigen::Map<Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(J[i], A_[i].rows(),
                                                                   A_[i].cols()) = A_[i];
      }
    }
    return true;
  }
  const std::vector<Eigen::MatrixXd>& A() const { return A_; }

 private:
  std::vector<Eigen::MatrixXd> A_;
  Eigen::VectorXd c_;
};

Eigen::MatrixXd random_matrix(std::mt19937& rng, int r, int c) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = n(rng);
  return m;
}

// Chain x1 — x2 — x3 — x4 with a prior on x1 and a measurement on x4 (2-D blocks). Marginalizing
// x1 and x2 must leave exactly the marginal information of the full problem on (x3, x4), and the
// reduced problem must have the same minimiser.
TEST(Marginalization, MatchesFullProblemOnLinearGaussianChain) {
  std::mt19937 rng(3);
  Eigen::Vector2d x[4];
  for (auto& xi : x) xi = Eigen::Vector2d::Random();
  std::vector<Factor> factors;
  const auto add = [&](std::vector<int> ids, int rows) {
    std::vector<Eigen::MatrixXd> A;
    for (size_t k = 0; k < ids.size(); ++k) A.push_back(random_matrix(rng, rows, 2));
    Factor f;
    f.cost = std::make_shared<LinearCost>(A, random_matrix(rng, rows, 1));
    for (int id : ids) f.blocks.push_back(x[id].data());
    factors.push_back(f);
  };
  add({0}, 2);
  add({0, 1}, 3);
  add({1, 2}, 2);
  add({2, 3}, 2);
  add({3}, 1);
  add({1, 3}, 2);  // a loop, so the prior couples x3 and x4 directly too

  std::vector<ParameterBlock> blocks;
  for (auto& xi : x) blocks.push_back({xi.data(), 2, nullptr});

  // Full information matrix, assembled independently from the A matrices.
  Eigen::MatrixXd H_full = Eigen::MatrixXd::Zero(8, 8);
  for (const auto& f : factors) {
    const auto& A = static_cast<const LinearCost&>(*f.cost).A();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(A[0].rows(), 8);
    for (size_t k = 0; k < A.size(); ++k) {
      const int id = static_cast<int>((f.blocks[k] - x[0].data()) / 2);
      J.middleCols(2 * id, 2) = A[k];
    }
    H_full += J.transpose() * J;
  }
  const Eigen::MatrixXd cov_full = H_full.inverse();

  const MarginalizationPrior prior = marginalize(factors, blocks, {x[0].data(), x[1].data()});
  ASSERT_EQ(prior.blocks.size(), 2u);
  // The prior's kept order follows first appearance: x3 (via x2—x3) then x4 (via x2—x4).
  EXPECT_EQ(prior.blocks[0].data, x[2].data());
  EXPECT_EQ(prior.blocks[1].data, x[3].data());
  // H* plus the factors not involving x1, x2 (here x3—x4 and the x4 measurement).
  Eigen::MatrixXd H_reduced = prior.H;
  for (const auto& f : factors) {
    const auto& A = static_cast<const LinearCost&>(*f.cost).A();
    bool touches_dropped = false;
    for (double* p : f.blocks) touches_dropped |= (p == x[0].data() || p == x[1].data());
    if (touches_dropped) continue;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(A[0].rows(), 4);
    for (size_t k = 0; k < A.size(); ++k) {
      J.middleCols(f.blocks[k] == x[2].data() ? 0 : 2, 2) = A[k];
    }
    H_reduced += J.transpose() * J;
  }
  const Eigen::MatrixXd cov_marginal = cov_full.bottomRightCorner(4, 4);
  EXPECT_LT((H_reduced.inverse() - cov_marginal).cwiseAbs().maxCoeff(), 1e-9 * cov_marginal.norm());
  EXPECT_LT((prior.J.transpose() * prior.J - prior.H).norm(), 1e-9 * prior.H.norm());

  // Same minimiser: solve full and reduced problems.
  Eigen::Vector2d full[4], reduced[2] = {x[2], x[3]};
  for (int i = 0; i < 4; ++i) full[i] = x[i];
  ceres::Problem::Options keep;
  keep.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem p_full(keep), p_red(keep);
  for (const auto& f : factors) {
    std::vector<double*> ptrs;
    for (double* p : f.blocks) ptrs.push_back(full[(p - x[0].data()) / 2].data());
    p_full.AddResidualBlock(f.cost.get(), nullptr, ptrs);
  }
  const Factor pf = prior.make_factor();
  p_red.AddResidualBlock(pf.cost.get(), nullptr, {reduced[0].data(), reduced[1].data()});
  for (const auto& f : factors) {
    std::vector<double*> ptrs;
    bool touches_dropped = false;
    for (double* p : f.blocks) {
      touches_dropped |= (p == x[0].data() || p == x[1].data());
      ptrs.push_back(p == x[2].data() ? reduced[0].data() : reduced[1].data());
    }
    if (!touches_dropped) p_red.AddResidualBlock(f.cost.get(), nullptr, ptrs);
  }
  ceres::Solver::Options opts;
  opts.max_num_iterations = 10;
  opts.function_tolerance = 1e-16;
  opts.gradient_tolerance = 1e-16;
  opts.parameter_tolerance = 1e-16;
  ceres::Solver::Summary s1, s2;
  ceres::Solve(opts, &p_full, &s1);
  ceres::Solve(opts, &p_red, &s2);
  EXPECT_LT((full[2] - reduced[0]).norm(), 1e-8);
  EXPECT_LT((full[3] - reduced[1]).norm(), 1e-8);
}

// Dropped blocks that connect to nothing kept leave an empty prior (marginalize() used to abort
// in Eigen on the 0×0 H*); a Schur complement of nothing is the system itself.
TEST(Marginalization, NothingKeptGivesAnEmptyPrior) {
  std::mt19937 rng(4);
  Eigen::Vector2d a = Eigen::Vector2d::Random(), b = Eigen::Vector2d::Random();
  std::vector<Factor> factors;
  factors.push_back(
      {std::make_shared<LinearCost>(std::vector<Eigen::MatrixXd>{random_matrix(rng, 2, 2)},
                                    random_matrix(rng, 2, 1)),
       nullptr,
       {a.data()}});
  factors.push_back(
      {std::make_shared<LinearCost>(std::vector<Eigen::MatrixXd>{random_matrix(rng, 3, 2)},
                                    random_matrix(rng, 3, 1)),
       nullptr,
       {b.data()}});
  const std::vector<ParameterBlock> blocks = {{a.data(), 2, nullptr}, {b.data(), 2, nullptr}};
  const MarginalizationPrior prior = marginalize(factors, blocks, {a.data()});
  EXPECT_TRUE(prior.blocks.empty());
  EXPECT_EQ(prior.J.rows(), 0);
  EXPECT_EQ(prior.r0.size(), 0);
  EXPECT_EQ(prior.H.size(), 0);
  EXPECT_EQ(prior.g.size(), 0);

  const Eigen::MatrixXd A = random_matrix(rng, 4, 3);
  const Eigen::MatrixXd H = A.transpose() * A;
  const Eigen::VectorXd g = random_matrix(rng, 3, 1);
  Eigen::MatrixXd H_star;
  Eigen::VectorXd g_star;
  schur_complement(H, g, 0, 1e-12, &H_star, &g_star);
  EXPECT_LT((H_star - H).norm(), 1e-15 * H.norm());
  EXPECT_EQ(g_star, g);
}

// A carried factor (the previous prior) enters the new prior even when it touches no dropped
// block: x1 — x2 with a measurement on x1, carried a factor on x3 alone. Dropping x1 leaves
// H* on x2 and the carried factor's AᵀA on x3, uncoupled.
TEST(Marginalization, CarriedFactorsEnterThePriorWithoutTouchingDroppedBlocks) {
  std::mt19937 rng(8);
  Eigen::Vector2d x[3];
  for (auto& xi : x) xi = Eigen::Vector2d::Random();
  const Eigen::MatrixXd A0 = random_matrix(rng, 2, 2), A01 = random_matrix(rng, 3, 2),
                        A11 = random_matrix(rng, 3, 2), A2 = random_matrix(rng, 2, 2);
  std::vector<Factor> factors, carried;
  factors.push_back(
      {std::make_shared<LinearCost>(std::vector<Eigen::MatrixXd>{A0}, random_matrix(rng, 2, 1)),
       nullptr,
       {x[0].data()}});
  factors.push_back({std::make_shared<LinearCost>(std::vector<Eigen::MatrixXd>{A01, A11},
                                                  random_matrix(rng, 3, 1)),
                     nullptr,
                     {x[0].data(), x[1].data()}});
  carried.push_back(
      {std::make_shared<LinearCost>(std::vector<Eigen::MatrixXd>{A2}, random_matrix(rng, 2, 1)),
       nullptr,
       {x[2].data()}});
  std::vector<ParameterBlock> blocks;
  for (auto& xi : x) blocks.push_back({xi.data(), 2, nullptr});
  const MarginalizationPrior prior = marginalize(factors, carried, blocks, {x[0].data()});
  ASSERT_EQ(prior.blocks.size(), 2u);
  EXPECT_EQ(prior.blocks[0].data, x[1].data());
  EXPECT_EQ(prior.blocks[1].data, x[2].data());
  const Eigen::MatrixXd Hmm = A0.transpose() * A0 + A01.transpose() * A01;
  const Eigen::MatrixXd H_x2 =
      A11.transpose() * A11 - A11.transpose() * A01 * Hmm.inverse() * A01.transpose() * A11;
  EXPECT_LT((prior.H.topLeftCorner(2, 2) - H_x2).norm(), 1e-9 * H_x2.norm());
  EXPECT_LT(prior.H.topRightCorner(2, 2).norm(), 1e-12);
  EXPECT_LT((prior.H.bottomRightCorner(2, 2) - A2.transpose() * A2).norm(),
            1e-9 * A2.squaredNorm());
  // Without the carried factor x3 is not part of the prior.
  EXPECT_EQ(marginalize(factors, blocks, {x[0].data()}).blocks.size(), 1u);
}

// A relative-pose factor between two PoseManifold blocks: r = Log-style residual of T_a⁻¹T_b vs z.
class RelativePoseCost final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  explicit RelativePoseCost(const SE3& z) : z_(z) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const auto pose = [](const double* d) {
      return SE3(Eigen::Quaterniond(d[6], d[3], d[4], d[5]), Eigen::Vector3d(d[0], d[1], d[2]));
    };
    const SE3 e = z_.inverse() * pose(x[0]).inverse() * pose(x[1]);
    Eigen::Map<Eigen::Matrix<double, 6, 1>>(r) << e.translation(), quat_log(e.quaternion());
    if (J) {  // numeric, through the ambient parameters: only used to build the test prior
      for (int b = 0; b < 2; ++b) {
        if (!J[b]) continue;
        for (int k = 0; k < 7; ++k) {
          double xp[7], xm[7];
          std::copy(x[b], x[b] + 7, xp);
          std::copy(x[b], x[b] + 7, xm);
          xp[k] += 1e-7;
          xm[k] -= 1e-7;
          double rp[6], rm[6];
          const double* args_p[2] = {b == 0 ? xp : x[0], b == 1 ? xp : x[1]};
          const double* args_m[2] = {b == 0 ? xm : x[0], b == 1 ? xm : x[1]};
          Evaluate(args_p, rp, nullptr);
          Evaluate(args_m, rm, nullptr);
          for (int i = 0; i < 6; ++i) J[b][i * 7 + k] = (rp[i] - rm[i]) / 2e-7;
        }
      }
    }
    return true;
  }

 private:
  SE3 z_;
};

TEST(Marginalization, PriorJacobianOnPoseManifoldMatchesNumeric) {
  const PoseManifold manifold;
  const auto make_pose = [](const Eigen::Vector3d& p, const Eigen::Vector3d& phi) {
    const Eigen::Quaterniond q = quat_exp(phi);
    return Eigen::Matrix<double, 7, 1>(p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  };
  Eigen::Matrix<double, 7, 1> a = make_pose({0, 0, 0}, {0.1, 0.2, 0.3});
  Eigen::Matrix<double, 7, 1> b = make_pose({1, 2, 3}, {-0.2, 0.4, 1.0});
  Eigen::Matrix<double, 7, 1> c = make_pose({2, 1, 3}, {0.3, -0.1, 1.5});
  std::vector<Factor> factors;
  const SE3 z_ab = SE3::exp((Vector6d() << 1, 2, 3, -0.3, 0.2, 0.7).finished());
  const SE3 z_bc = SE3::exp((Vector6d() << 1, -1, 0, 0.5, -0.5, 0.5).finished());
  factors.push_back({std::make_shared<RelativePoseCost>(z_ab), nullptr, {a.data(), b.data()}});
  factors.push_back({std::make_shared<RelativePoseCost>(z_bc), nullptr, {a.data(), c.data()}});
  const std::vector<ParameterBlock> blocks = {
      {a.data(), 7, &manifold}, {b.data(), 7, &manifold}, {c.data(), 7, &manifold}};
  const MarginalizationPrior prior = marginalize(factors, blocks, {a.data()});
  ASSERT_EQ(prior.blocks.size(), 2u);
  // Two 6-D factors through a leave exactly the 6-D relative constraint between b and c.
  EXPECT_EQ(prior.J.rows(), 6);
  const auto cost = prior.make_cost();

  // Evaluate away from the linearization point and compare d r(x ⊞ δ)/dδ over both blocks.
  const Eigen::Matrix<double, 7, 1> xb = make_pose({1.1, 2.2, 2.9}, {-0.1, 0.5, 1.2});
  const Eigen::Matrix<double, 7, 1> xc = make_pose({2.3, 0.8, 3.1}, {0.2, -0.3, 1.4});
  const auto residual_at = [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
    Eigen::Matrix<double, 7, 1> db, dc;
    manifold.Plus(xb.data(), d.data(), db.data());
    manifold.Plus(xc.data(), d.data() + 6, dc.data());
    Eigen::VectorXd r(cost->num_residuals());
    const double* args[2] = {db.data(), dc.data()};
    cost->Evaluate(args, r.data(), nullptr);
    return r;
  };
  const Eigen::MatrixXd Jn = test::numeric_jacobian(residual_at, 12);
  Eigen::Matrix<double, -1, 7, Eigen::RowMajor> Jb(cost->num_residuals(), 7),
      Jc(cost->num_residuals(), 7);
  double* jac[2] = {Jb.data(), Jc.data()};
  Eigen::VectorXd r(cost->num_residuals());
  const double* args[2] = {xb.data(), xc.data()};
  ASSERT_TRUE(cost->Evaluate(args, r.data(), jac));
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus_b, plus_c;
  manifold.PlusJacobian(xb.data(), plus_b.data());
  manifold.PlusJacobian(xc.data(), plus_c.data());
  Eigen::MatrixXd J_tangent(cost->num_residuals(), 12);
  J_tangent << Jb * plus_b, Jc * plus_c;
  EXPECT_LT(test::max_relative_error(J_tangent, Jn), 1e-6);

  // At the linearization point the prior's gradient is g* and its residual r0.
  const double* args0[2] = {b.data(), c.data()};
  cost->Evaluate(args0, r.data(), nullptr);
  EXPECT_LT((r - prior.r0).norm(), 1e-12);
}

}  // namespace
}  // namespace lpvimo

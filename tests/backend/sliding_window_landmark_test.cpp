// Visual landmarks in the sliding window: their inverse-depth blocks, removal with their
// factors, and marginalization together with their anchor state.
#include <ceres/normal_prior.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "lpvimo/backend/pose_prior_factor.hpp"
#include "lpvimo/backend/sliding_window.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/vision/reprojection_factor.hpp"

namespace lpvimo {
namespace {

// A camera looking along body x (z forward, x right = body −y, y down = body −z).
SE3 camera_extrinsic() {
  Eigen::Matrix3d R_bc;
  R_bc << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return SE3(R_bc, Eigen::Vector3d(0.1, 0.0, 0.2));
}

Eigen::Vector2d observe(const Eigen::Vector3d& p_w, const SE3& T_w_b, const SE3& T_b_c) {
  const Eigen::Vector3d p_c = (T_w_b * T_b_c).inverse() * p_w;
  return p_c.head<2>() / p_c.z();
}

// Three states driving forward, their velocities and biases held by unit priors, the first pose
// tightly and the others loosely; landmarks ahead, anchored at states 0 and 1.
struct LandmarkScene {
  SlidingWindow window{SlidingWindow::Options{}};
  std::vector<SE3> truth;
  std::vector<double> rho_truth;  // by landmark id
  SE3 T_b_c = camera_extrinsic();

  LandmarkScene() {
    for (int i = 0; i < 3; ++i) {
      truth.emplace_back(so3_exp(Eigen::Vector3d(0, 0, 0.05 * i)),
                         Eigen::Vector3d(0.6 * i, 0.1 * i, 0.0));
      NavState s;
      s.t_ns = (i + 1) * 100'000'000LL;
      s.p_w_b = truth.back().translation();
      s.q_w_b = truth.back().quaternion();
      WindowState& st = window.push(s);
      Matrix6d W = Matrix6d::Identity() * (i == 0 ? 1e3 : 1.0);
      window.add_factor({make_pose_prior_factor(truth.back(), W), nullptr, {st.pose.data()}});
      for (double* b : {st.v_w.data(), st.b_a.data(), st.b_g.data()}) {
        window.add_factor({std::make_shared<ceres::NormalPrior>(Eigen::Matrix3d::Identity(),
                                                                Eigen::Vector3d::Zero()),
                           nullptr,
                           {b}});
      }
    }
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> ahead(5.0, 12.0), side(-2.0, 2.0);
    const Eigen::Matrix2d W = reprojection_sqrt_information(300, 300, 1.0);
    for (std::uint64_t id = 0; id < 20; ++id) {
      const int anchor = id < 10 ? 0 : 1;
      const Eigen::Vector3d p_w(ahead(rng), side(rng), side(rng) / 2);
      const SE3 T_w_c = truth[anchor] * T_b_c;
      rho_truth.push_back(1.0 / (T_w_c.inverse() * p_w).z());
      WindowLandmark& l = window.add_landmark(id, window.state(anchor), rho_truth.back());
      for (int j = anchor + 1; j < 3; ++j) {
        window.add_factor(
            {make_reprojection_factor(
                 {observe(p_w, truth[anchor], T_b_c), observe(p_w, truth[j], T_b_c)}, T_b_c, W),
             nullptr,
             {window.state(anchor).pose.data(), window.state(j).pose.data(),
              l.inverse_depth.data()}});
      }
    }
  }
};

TEST(SlidingWindowLandmarks, MarginalizedWithTheirAnchorKeepingTheInformation) {
  LandmarkScene scene;
  SlidingWindow& w = scene.window;
  EXPECT_EQ(w.num_landmarks(), 20u);
  const std::size_t factors_before = w.num_factors();
  // At the truth the linearization is exact for the marginal of the kept states: the newest
  // state's covariance must be the same before and after the Schur complement.
  const Eigen::Matrix<double, 15, 15> P_before = w.newest_covariance();
  w.marginalize_oldest();
  EXPECT_EQ(w.size(), 2u);
  EXPECT_EQ(w.num_landmarks(), 10u);  // those anchored at state 0 went with it
  EXPECT_EQ(w.landmark(3), nullptr);
  ASSERT_NE(w.landmark(15), nullptr);
  // Gone: state 0's 4 priors and the 10 landmarks' 2 factors each.
  EXPECT_EQ(w.num_factors(), factors_before - 4 - 20);
  EXPECT_TRUE(w.has_prior());
  const Eigen::Matrix<double, 15, 15> P_after = w.newest_covariance();
  EXPECT_LT((P_after - P_before).norm(), 1e-6 * P_before.norm());
  // The newest attitude is visual: far tighter than its own 1 rad prior. (Its position is not:
  // one camera leaves the scale to the 1 m prior.)
  EXPECT_LT(P_after.diagonal().segment(3, 3).maxCoeff(), 1e-4);
  EXPECT_GT(P_after(0, 0), 0.1);

  // Perturbed, the window (prior, the remaining landmarks) returns to the noise-free truth.
  for (std::size_t i = 0; i < w.size(); ++i) {
    w.state(i).pose[0] += 0.05;
    w.state(i).pose[1] -= 0.03;
  }
  for (const std::uint64_t id : w.landmark_ids()) w.landmark(id)->inverse_depth[0] *= 1.3;
  const SolveReport report = w.optimize();
  ASSERT_TRUE(report.usable) << report.message;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector3d p(w.state(i).pose[0], w.state(i).pose[1], w.state(i).pose[2]);
    EXPECT_LT((p - scene.truth[i + 1].translation()).norm(), 1e-5) << "state " << i;
  }
  for (const std::uint64_t id : w.landmark_ids()) {
    EXPECT_NEAR(w.landmark(id)->inverse_depth[0], scene.rho_truth[id], 1e-5);
  }
}

TEST(SlidingWindowLandmarks, RemovalTakesTheFactorsAndBadLandmarksAreRefused) {
  LandmarkScene scene;
  SlidingWindow& w = scene.window;
  const std::size_t factors = w.num_factors();
  EXPECT_TRUE(w.remove_landmark(4));   // anchored at 0, observed at 1 and 2
  EXPECT_TRUE(w.remove_landmark(12));  // anchored at 1, observed at 2
  EXPECT_FALSE(w.remove_landmark(4));
  EXPECT_EQ(w.num_factors(), factors - 3);
  EXPECT_EQ(w.num_landmarks(), 18u);

  EXPECT_THROW(w.add_landmark(5, w.state(0), 0.2), Error);  // duplicate id
  EXPECT_THROW(w.add_landmark(50, w.state(0), 0.0), InputError);
  EXPECT_THROW(w.add_landmark(50, w.state(0), std::nan("")), InputError);
  WindowState outside;
  EXPECT_THROW(w.add_landmark(50, outside, 0.2), Error);
  double stray = 1.0;
  EXPECT_THROW(w.add_factor({std::make_shared<ceres::NormalPrior>(Eigen::Matrix<double, 1, 1>(1.0),
                                                                  Eigen::Matrix<double, 1, 1>(0.0)),
                             nullptr,
                             {&stray}}),
               Error);
  w.clear();
  EXPECT_EQ(w.num_landmarks(), 0u);
}

}  // namespace
}  // namespace lpvimo

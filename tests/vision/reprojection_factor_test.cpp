#include "lpvimo/vision/reprojection_factor.hpp"

#include <ceres/cost_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "cost_check.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

// A forward-looking camera (z forward) on a body with x forward, z up, as in the simulator.
SE3 camera_extrinsic() {
  Eigen::Matrix3d R_bc;
  R_bc << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return SE3(R_bc * so3_exp(Eigen::Vector3d(0.01, -0.02, 0.015)), Eigen::Vector3d(0.2, 0.05, 0.3));
}

std::vector<double> pose_block(const SE3& T) {
  const Eigen::Quaterniond& q = T.quaternion();
  return {
      T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w()};
}

SE3 pose_from_block(const std::vector<double>& x) {
  return SE3(Eigen::Quaterniond(x[6], x[3], x[4], x[5]).normalized(),
             Eigen::Vector3d(x[0], x[1], x[2]));
}

// The normalized coordinates of a world point seen from body pose T_w_b.
Eigen::Vector2d observe(const Eigen::Vector3d& p_w, const SE3& T_w_b, const SE3& T_b_c) {
  const Eigen::Vector3d p_c = (T_w_b * T_b_c).inverse() * p_w;
  return p_c.head<2>() / p_c.z();
}

double inverse_depth(const Eigen::Vector3d& p_w, const SE3& T_w_b, const SE3& T_b_c) {
  return 1.0 / ((T_w_b * T_b_c).inverse() * p_w).z();
}

const SE3 kPoseI(so3_exp(Eigen::Vector3d(0.02, -0.01, 0.4)), Eigen::Vector3d(1.0, 2.0, 0.9));
const SE3 kPoseJ(so3_exp(Eigen::Vector3d(-0.03, 0.02, 0.55)), Eigen::Vector3d(1.6, 2.4, 0.95));

TEST(ReprojectionFactor, VanishesAtTheTruthAndMatchesTheCameraModel) {
  const SE3 T_b_c = camera_extrinsic();
  const Eigen::Vector3d p_w = kPoseI * Eigen::Vector3d(6.0, 0.8, 0.5);  // ahead of the body
  const ReprojectionObservation obs{observe(p_w, kPoseI, T_b_c), observe(p_w, kPoseJ, T_b_c)};
  const double rho = inverse_depth(p_w, kPoseI, T_b_c);
  ASSERT_GT(rho, 0.0);
  const auto cost =
      make_reprojection_factor(obs, T_b_c, reprojection_sqrt_information(400, 410, 1));
  std::vector<double> xi = pose_block(kPoseI), xj = pose_block(kPoseJ);
  const double* args[3] = {xi.data(), xj.data(), &rho};
  Eigen::Vector2d r;
  ASSERT_TRUE(cost->Evaluate(args, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  EXPECT_LT((landmark_in_observing_camera(obs.xy_anchor, rho, kPoseI, kPoseJ, T_b_c) -
             (kPoseJ * T_b_c).inverse() * p_w)
                .norm(),
            1e-9);

  // One pixel of error at j along x reads 1/σ = 1 residual unit with fx = 400 px.
  ReprojectionObservation shifted = obs;
  shifted.xy_observed.x() += 1.0 / 400.0;
  const auto cost2 =
      make_reprojection_factor(shifted, T_b_c, reprojection_sqrt_information(400, 410, 1));
  ASSERT_TRUE(cost2->Evaluate(args, r.data(), nullptr));
  EXPECT_NEAR(r.x(), -1.0, 1e-9);
  EXPECT_NEAR(r.y(), 0.0, 1e-9);
}

TEST(ReprojectionFactor, AnalyticJacobiansMatchNumericDifferentiation) {
  const SE3 T_b_c = camera_extrinsic();
  const PoseManifold manifold;
  // A near landmark, a far one (small ρ), and one seen off the image centre.
  for (const Eigen::Vector3d& p_b : {Eigen::Vector3d(2.0, 0.3, -0.2), Eigen::Vector3d(80, -5, 3),
                                     Eigen::Vector3d(4.0, 2.5, 1.5)}) {
    const Eigen::Vector3d p_w = kPoseI * p_b;
    ReprojectionObservation obs{observe(p_w, kPoseI, T_b_c), observe(p_w, kPoseJ, T_b_c)};
    obs.xy_observed += Eigen::Vector2d(0.004, -0.003);  // a residual away from zero
    const auto cost =
        make_reprojection_factor(obs, T_b_c, reprojection_sqrt_information(300, 310, 1.5));
    std::vector<double> xi = pose_block(kPoseI), xj = pose_block(kPoseJ);
    double rho = 1.2 * inverse_depth(p_w, kPoseI, T_b_c);
    SCOPED_TRACE(testing::Message() << "landmark " << p_b.transpose() << ", rho " << rho);
    const double* args[3] = {xi.data(), xj.data(), &rho};
    Eigen::Vector2d r;
    ASSERT_TRUE(cost->Evaluate(args, r.data(), nullptr));
    test::expect_jacobians_match(*cost, {xi.data(), xj.data(), &rho},
                                 {&manifold, &manifold, nullptr}, 1e-6, 1e-5);
  }
}

TEST(ReprojectionFactor, EachSideMayHaveItsOwnExtrinsic) {
  // The anchor seen 30 ms before its state, the observation 20 ms after its own: each side's
  // camera is the body's motion to the frame composed with the mounting.
  const SE3 T_b_c = camera_extrinsic();
  const SE3 T_bi_ci =
      SE3(quat_exp(Eigen::Vector3d(0, 0, -0.006)), Eigen::Vector3d(-0.03, 0, 0)) * T_b_c;
  const SE3 T_bj_cj =
      SE3(quat_exp(Eigen::Vector3d(0.001, 0, 0.004)), Eigen::Vector3d(0.02, 0.001, 0)) * T_b_c;
  const Eigen::Vector3d p_w = kPoseI * Eigen::Vector3d(5.0, -0.6, 0.4);
  const ReprojectionObservation obs{observe(p_w, kPoseI, T_bi_ci), observe(p_w, kPoseJ, T_bj_cj)};
  const auto cost =
      make_reprojection_factor(obs, T_bi_ci, T_bj_cj, reprojection_sqrt_information(300, 300, 1));
  std::vector<double> xi = pose_block(kPoseI), xj = pose_block(kPoseJ);
  double rho = inverse_depth(p_w, kPoseI, T_bi_ci);
  const double* args[3] = {xi.data(), xj.data(), &rho};
  Eigen::Vector2d r;
  ASSERT_TRUE(cost->Evaluate(args, r.data(), nullptr));
  EXPECT_LT(r.norm(), 1e-9);
  // With one extrinsic for both the 20–30 ms of motion show as a residual.
  const auto same =
      make_reprojection_factor(obs, T_b_c, reprojection_sqrt_information(300, 300, 1));
  ASSERT_TRUE(same->Evaluate(args, r.data(), nullptr));
  EXPECT_GT(r.norm(), 1.0);
  rho *= 0.8;
  const PoseManifold manifold;
  test::expect_jacobians_match(*cost, {xi.data(), xj.data(), &rho}, {&manifold, &manifold, nullptr},
                               1e-6, 1e-5);
}

TEST(ReprojectionFactor, RefusesLandmarksBehindTheCameraAndBadInput) {
  const SE3 T_b_c = camera_extrinsic();
  const ReprojectionObservation obs{Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.1, 0.0)};
  const auto cost = make_reprojection_factor(obs, T_b_c, Eigen::Matrix2d::Identity());
  std::vector<double> xi = pose_block(kPoseI);
  // Pose j turned half round: the landmark 5 m ahead of i is behind j's camera.
  const SE3 T_turned(kPoseI.quaternion() * quat_exp(Eigen::Vector3d(0, 0, M_PI)),
                     kPoseI.translation());
  std::vector<double> xj = pose_block(T_turned);
  double rho = 0.2;
  const double* args[3] = {xi.data(), xj.data(), &rho};
  Eigen::Vector2d r;
  EXPECT_FALSE(cost->Evaluate(args, r.data(), nullptr));
  const std::vector<double> same = pose_block(kPoseI);
  std::copy(same.begin(), same.end(), xj.begin());  // args[1] keeps pointing at xj's buffer
  EXPECT_TRUE(cost->Evaluate(args, r.data(), nullptr));
  rho = 0.0;
  EXPECT_FALSE(cost->Evaluate(args, r.data(), nullptr));
  rho = -0.1;
  EXPECT_FALSE(cost->Evaluate(args, r.data(), nullptr));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_reprojection_factor({Eigen::Vector2d(nan, 0), Eigen::Vector2d::Zero()}, T_b_c,
                                        Eigen::Matrix2d::Identity()),
               InputError);
  EXPECT_THROW(
      make_reprojection_factor(obs, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(nan, 0, 0)),
                               Eigen::Matrix2d::Identity()),
      InputError);
  EXPECT_THROW(reprojection_sqrt_information(400, 0, 1), InputError);
  EXPECT_THROW(reprojection_sqrt_information(400, 400, nan), InputError);
}

// The factor in use: two known poses fix the gauge and the scale; a third pose and the
// landmarks' inverse depths, started far off, are recovered from noise-free observations.
TEST(ReprojectionFactor, RecoversAPoseAndInverseDepthsInASolve) {
  const SE3 T_b_c = camera_extrinsic();
  const SE3 T_k(so3_exp(Eigen::Vector3d(0.01, 0.03, 0.7)), Eigen::Vector3d(2.1, 2.9, 0.85));
  const std::vector<SE3> truth = {kPoseI, kPoseJ, T_k};
  std::vector<std::vector<double>> poses;
  for (const SE3& T : truth) poses.push_back(pose_block(T));
  // Pose k started 0.3 m and 3° away.
  poses[2] =
      pose_block(SE3::exp((Vector6d() << 0.2, -0.2, 0.1, 0.03, -0.03, 0.03).finished()) * T_k);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> lateral(-3.0, 3.0), ahead(4.0, 15.0);
  const int kLandmarks = 40;
  std::vector<double> rho(kLandmarks), rho_true(kLandmarks);
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(options);
  PoseManifold manifold;
  std::vector<std::shared_ptr<ceres::CostFunction>> costs;
  for (auto& p : poses) problem.AddParameterBlock(p.data(), 7, &manifold);
  problem.SetParameterBlockConstant(poses[0].data());
  problem.SetParameterBlockConstant(poses[1].data());
  const Eigen::Matrix2d W = reprojection_sqrt_information(300, 300, 1.0);
  for (int l = 0; l < kLandmarks; ++l) {
    // Ahead of the middle pose, within a few metres of its optical axis.
    const Eigen::Vector3d p_w =
        kPoseJ * Eigen::Vector3d(ahead(rng), lateral(rng), lateral(rng) / 3);
    rho_true[l] = inverse_depth(p_w, truth[0], T_b_c);
    rho[l] = 0.5 * rho_true[l];
    for (int j = 1; j < 3; ++j) {
      costs.push_back(make_reprojection_factor(
          {observe(p_w, truth[0], T_b_c), observe(p_w, truth[j], T_b_c)}, T_b_c, W));
      problem.AddResidualBlock(costs.back().get(), nullptr, poses[0].data(), poses[j].data(),
                               &rho[l]);
    }
  }
  ceres::Solver::Options solver;
  solver.max_num_iterations = 50;
  solver.function_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  const SE3 T_est = pose_from_block(poses[2]);
  EXPECT_LT((T_est.translation() - T_k.translation()).norm(), 1e-6);
  EXPECT_LT(quat_log(T_est.quaternion().conjugate() * T_k.quaternion()).norm(), 1e-7);
  for (int l = 0; l < kLandmarks; ++l) EXPECT_NEAR(rho[l], rho_true[l], 1e-6 * rho_true[l]);
}

}  // namespace
}  // namespace lpvimo

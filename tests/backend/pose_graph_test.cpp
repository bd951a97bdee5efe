#include "lpvimo/backend/pose_graph.hpp"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "cost_check.hpp"
#include "lpvimo/backend/relative_pose_factor.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

std::array<double, 7> block(const SE3& T) {
  const Eigen::Quaterniond& q = T.quaternion();
  const Eigen::Vector3d& p = T.translation();
  return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
}

TEST(RelativePoseFactor, VanishesAtTheMeasurementAndJacobiansMatch) {
  const SE3 T_i(quat_exp(Eigen::Vector3d(0.3, -0.2, 2.0)), Eigen::Vector3d(1, 2, 3));
  const SE3 T_j(quat_exp(Eigen::Vector3d(0.1, 0.4, -1.0)), Eigen::Vector3d(-0.5, 2.5, 3.3));
  const auto cost = make_relative_pose_factor(T_i.inverse() * T_j, 0.01, 0.002);
  auto xi = block(T_i), xj = block(T_j);
  double r[6];
  const double* args[] = {xi.data(), xj.data()};
  ASSERT_TRUE(cost->Evaluate(args, r, nullptr));
  EXPECT_LT(Eigen::Map<Vector6d>(r).norm(), 1e-9);

  // Away from the measurement (both poses moved), through the manifold.
  xi = block(SE3(quat_exp(Eigen::Vector3d(0.5, -0.1, 2.3)), Eigen::Vector3d(1.2, 1.9, 3.1)));
  xj = block(SE3(quat_exp(Eigen::Vector3d(-0.2, 0.6, -0.7)), Eigen::Vector3d(-0.4, 2.8, 3.0)));
  const PoseManifold pm;
  test::expect_jacobians_match(*cost, {xi.data(), xj.data()}, {&pm, &pm}, 1e-6);
  EXPECT_THROW(make_relative_pose_factor(SE3(), 0.0, 0.1), InputError);
  EXPECT_THROW(make_relative_pose_factor(SE3(), 0.1, std::nan("")), InputError);
}

// A cart drives a 20 × 12 m zigzag at 0.9 m over a floor with a 15 cm kerb in the middle of one
// leg; the odometry is exact but its world frame is tilted by 5.7 mrad about the first pose (a
// static start with an accelerometer bias of 0.056 m/s²). The height readings (σ 1 cm) re-level
// the whole path, first pose included; the kerb is its own level.
struct TiltedPath {
  std::vector<PoseGraphNode> truth, odometry;
  std::vector<PoseGraphHeight> heights;
};

TiltedPath make_tilted_path(double tilt_rad) {
  TiltedPath p;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  const RangeBeam beam =
      RangeBeam::from(SE3(Eigen::Matrix3d::Identity(), {0.1, 0, -0.2}), Eigen::Vector3d(0, 0, -1));
  const SE3 T_w_b0(rotation_from_rpy(0, 0, 0.3), Eigen::Vector3d(0, 0, 0.9));
  const SE3 tilt(so3_exp(Eigen::Vector3d(tilt_rad * 0.8, -tilt_rad * 0.6, 0.0)), {0, 0, 0});
  // The odometry frame: tilted about the first pose.
  const SE3 T_odo_w = T_w_b0 * tilt * T_w_b0.inverse();
  for (int k = 0; k < 1500; ++k) {
    const double t = 0.1 * k;
    const double x = 20.0 * std::abs(std::sin(0.02 * t)), y = 12.0 * std::sin(0.05 * t);
    const double yaw = 0.3 + 0.8 * std::sin(0.03 * t);
    const SE3 T(rotation_from_rpy(0.01 * std::sin(t), 0.0, yaw), Eigen::Vector3d(x, y, 0.9));
    const TimeNs t_ns = s_to_ns(t);
    p.truth.push_back({t_ns, T, k > 0});
    p.odometry.push_back({t_ns, T_odo_w * T, k > 0});
    const bool on_kerb = x > 8.0 && x < 11.0 && y > 0.0;
    const double ground = on_kerb ? 0.15 : 0.0;
    // True range down to the ground, with noise.
    const Eigen::Vector3d origin = T * beam.p_b_r, dir = T.rotation() * beam.u_b;
    const double range = (ground - origin.z()) / dir.z() + noise(rng);
    p.heights.push_back({t_ns, beam, range, on_kerb ? 1 : 0, 0.0, 0.01});
  }
  return p;
}

double tilt_between(const SE3& a, const SE3& b) {
  const Eigen::Vector3d z = (a.rotation() * b.rotation().transpose()).col(2);
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

TEST(PoseGraph, HeightReadingsRelevelATiltedPath) {
  const double tilt = 5.7e-3;
  const TiltedPath p = make_tilted_path(tilt);
  PoseGraphConfig cfg;
  cfg.enabled = true;
  const SmoothedTrajectory s = solve_pose_graph(p.odometry, p.heights, cfg, RobustLossConfig{});
  ASSERT_EQ(s.poses.size(), p.truth.size());
  EXPECT_EQ(s.report.height_factors + s.report.sloped_heights, p.heights.size());
  EXPECT_LT(s.report.sloped_heights, p.heights.size() / 5);  // the metre around the kerb edges
  EXPECT_EQ(s.report.relative_factors, p.truth.size() - 1);

  EXPECT_EQ(s.report.levels, 2u);
  EXPECT_EQ(s.report.unmatched_heights, 0u);
  double max_dz_before = 0.0, max_dz_after = 0.0, max_tilt_after = 0.0;
  for (std::size_t k = 0; k < p.truth.size(); ++k) {
    const double z = p.truth[k].T_w_b.translation().z();
    max_dz_before = std::max(max_dz_before, std::abs(p.odometry[k].T_w_b.translation().z() - z));
    max_dz_after = std::max(max_dz_after, std::abs(s.poses[k].T_w_b.translation().z() - z));
    max_tilt_after = std::max(max_tilt_after, tilt_between(s.poses[k].T_w_b, p.truth[k].T_w_b));
  }
  std::printf("z error before %.4f m, after %.4f m; tilt after %.3f mrad; %d iterations\n",
              max_dz_before, max_dz_after, 1e3 * max_tilt_after, s.report.iterations);
  EXPECT_GT(max_dz_before, 0.05);
  EXPECT_LT(max_dz_after, 0.01);
  EXPECT_LT(max_tilt_after, 0.1 * tilt);  // the first pose included
  EXPECT_LT(tilt_between(s.poses.front().T_w_b, p.truth.front().T_w_b), 0.1 * tilt);
  // x, y and yaw stay where the odometry put them (the anchors' gauge): within the tilt's
  // own horizontal effect.
  for (std::size_t k = 0; k < p.truth.size(); k += 100) {
    const Eigen::Vector3d d = s.poses[k].T_w_b.translation() - p.odometry[k].T_w_b.translation();
    EXPECT_LT(d.head<2>().norm(), 0.01) << k;
  }
}

TEST(PoseGraph, WithoutHeightsTheOdometryIsKept) {
  const TiltedPath p = make_tilted_path(5.7e-3);
  PoseGraphConfig cfg;
  cfg.enabled = true;
  const SmoothedTrajectory s = solve_pose_graph(p.odometry, {}, cfg, RobustLossConfig{});
  for (std::size_t k = 0; k < p.odometry.size(); ++k) {
    EXPECT_LT((s.poses[k].T_w_b.translation() - p.odometry[k].T_w_b.translation()).norm(), 1e-6);
  }
}

TEST(PoseGraph, ChainBreaksUnmatchedReadingsAndBadInput) {
  TiltedPath p = make_tilted_path(0.0);
  p.odometry[700].follows_previous = false;  // a reinitialization
  p.heights.push_back(p.heights.back());
  p.heights.back().t_ns += 1;  // not a node's stamp
  PoseGraphConfig cfg;
  const SmoothedTrajectory s = solve_pose_graph(p.odometry, p.heights, cfg, RobustLossConfig{});
  EXPECT_EQ(s.report.relative_factors, p.odometry.size() - 2);
  EXPECT_EQ(s.report.unmatched_heights, 1u);
  for (std::size_t k = 0; k < p.truth.size(); k += 50) {
    EXPECT_LT((s.poses[k].T_w_b.translation() - p.truth[k].T_w_b.translation()).norm(), 0.01);
  }
  std::swap(p.odometry[3], p.odometry[4]);
  EXPECT_THROW(solve_pose_graph(p.odometry, p.heights, cfg, RobustLossConfig{}), InputError);
  EXPECT_TRUE(solve_pose_graph({}, {}, cfg, RobustLossConfig{}).poses.empty());
}

// A config built in code, a NaN pose or a NaN range used to run Ceres into a failed solve
// that returned the input poses unchanged (or NaN), and a NaN range dropped its neighbours'
// readings as sloped ground: each is refused with the reason.
TEST(PoseGraph, RefusesABadConfigAndNonFiniteInput) {
  const TiltedPath p = make_tilted_path(5.7e-3);
  PoseGraphConfig cfg;
  cfg.anchor_position_sigma_m = 0.0;
  EXPECT_THROW(solve_pose_graph(p.odometry, p.heights, cfg, RobustLossConfig{}), ConfigError);
  cfg = PoseGraphConfig{};
  cfg.max_iterations = -1;
  EXPECT_THROW(cfg.validate(), ConfigError);
  cfg = PoseGraphConfig{};
  std::vector<PoseGraphNode> nodes = p.odometry;
  nodes[10].T_w_b = SE3(Eigen::Quaterniond::Identity(),
                        Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  EXPECT_THROW(solve_pose_graph(nodes, p.heights, cfg, RobustLossConfig{}), InputError);
  std::vector<PoseGraphHeight> heights = p.heights;
  heights[5].range_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solve_pose_graph(p.odometry, heights, cfg, RobustLossConfig{}), InputError);
  EXPECT_NO_THROW(solve_pose_graph(p.odometry, p.heights, cfg, RobustLossConfig{}));
}

}  // namespace
}  // namespace lpvimo

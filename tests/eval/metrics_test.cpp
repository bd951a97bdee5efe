// Error statistics, APE, and RPE with evo's pair selection.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/eval/metrics.hpp"
#include "test_trajectories.hpp"

namespace lpvimo {
namespace {

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

/// Unrotated poses at the given x positions, 1 s apart.
PoseTrajectory along_x(std::initializer_list<double> xs) {
  PoseTrajectory t;
  t.name = "along_x";
  for (const double x : xs) {
    t.push_back(static_cast<TimeNs>(t.size()) * 1'000'000'000,
                SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0)));
  }
  return t;
}

TEST(ComputeStats, MatchesNumpyDefinitions) {
  const ErrorStats s = compute_stats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // mean of the two middle values
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.stddev, std::sqrt(1.25));  // divisor n, as np.std
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(compute_stats({3.0, 1.0, 2.0}).median, 2.0);
  EXPECT_THROW(compute_stats({}), InputError);
}

TEST(ComputeApe, TranslationAndRotationErrors) {
  const PoseTrajectory ref = test::random_walk(30, 11);
  EXPECT_EQ(compute_ape(ref, ref).translation.max, 0.0);

  PoseTrajectory est = ref;
  for (Eigen::Matrix4d& T : est.T_w_b) {
    T.block<3, 1>(0, 3) += Eigen::Vector3d(1.0, 2.0, -2.0);                    // 3 m off
    T.block<3, 3>(0, 0) = T.block<3, 3>(0, 0) * rotation_from_rpy(0, 0, 0.1);  // 0.1 rad off
  }
  const ApeResult ape = compute_ape(ref, est);
  EXPECT_NEAR(ape.translation.rmse, 3.0, 1e-12);
  EXPECT_NEAR(ape.translation.stddev, 0.0, 1e-12);
  EXPECT_NEAR(ape.rotation.mean, 0.1, 1e-12);
  EXPECT_TRUE(ape.translation_xyz_m[5].isApprox(Eigen::Vector3d(1.0, 2.0, -2.0), 1e-12));
  EXPECT_TRUE(ape.translation_axis_rmse_m.isApprox(Eigen::Vector3d(1.0, 2.0, 2.0), 1e-12));

  // Errors alternating ±0.3 m on x and a constant 0.4 m on z: per-axis RMSE 0.3 / 0 / 0.4, total
  // 0.5.
  PoseTrajectory mixed = ref;
  for (std::size_t i = 0; i < mixed.size(); ++i) {
    mixed.T_w_b[i].block<3, 1>(0, 3) += Eigen::Vector3d(i % 2 ? 0.3 : -0.3, 0.0, 0.4);
  }
  const ApeResult axes = compute_ape(ref, mixed);
  EXPECT_TRUE(axes.translation_axis_rmse_m.isApprox(Eigen::Vector3d(0.3, 0.0, 0.4), 1e-12));
  EXPECT_NEAR(axes.translation_axis_rmse_m.norm(), axes.translation.rmse, 1e-12);
  EXPECT_THROW(compute_ape(ref, test::random_walk(29, 11)), InputError);
}

TEST(RpePairs, FramesConsecutiveAndAll) {
  const PoseTrajectory t = test::straight_line(10);
  RpeOptions o;
  o.delta = 3;
  EXPECT_EQ(rpe_pairs(t, o), (Pairs{{0, 3}, {3, 6}, {6, 9}}));
  o.all_pairs = true;
  EXPECT_EQ(rpe_pairs(t, o).size(), 7u);
  EXPECT_EQ(rpe_pairs(t, o).back(), (std::pair<std::size_t, std::size_t>{6, 9}));
  o.delta = 2.5;
  EXPECT_THROW(rpe_pairs(t, o), ConfigError);
  o.delta = 10;
  EXPECT_THROW(rpe_pairs(t, o), InputError);  // no pair fits in 10 poses
}

TEST(RpePairs, MetresFollowEvoConsecutiveRule) {
  // 1 m steps: the path first reaches 10 m at index 10, then every 10 poses.
  const PoseTrajectory t = test::straight_line(35);
  RpeOptions o;
  o.delta = 10.0;
  o.unit = RpeUnit::kMeters;
  EXPECT_EQ(rpe_pairs(t, o), (Pairs{{10, 20}, {20, 30}}));
  // 0.7 m steps: 14 steps make 9.8 m, 15 make 10.5 m ≥ 10 m, so a record every 15 poses.
  EXPECT_EQ(rpe_pairs(test::straight_line(50, 0.7), o), (Pairs{{15, 30}, {30, 45}}));
  // All pairs: every i whose best j lies within 10 % (1 m) of 10 m: j = i + 10 up to i = 24, and
  // i = 25 still pairs with the last pose, 9 m on.
  o.all_pairs = true;
  const Pairs all = rpe_pairs(t, o);
  ASSERT_EQ(all.size(), 26u);
  EXPECT_EQ(all.front(), (std::pair<std::size_t, std::size_t>{0, 10}));
  EXPECT_EQ(all[24], (std::pair<std::size_t, std::size_t>{24, 34}));
  EXPECT_EQ(all.back(), (std::pair<std::size_t, std::size_t>{25, 34}));
}

TEST(RpePairs, FramesDeltaAtOrBeyondTheLengthGivesNoPairs) {
  // A delta too large for size_t must not be cast (undefined; it came out as 0: pairs (i, i)).
  const PoseTrajectory t = test::straight_line(10);
  RpeOptions o;
  o.all_pairs = true;
  o.delta = 1e30;
  ASSERT_THAT([&] { rpe_pairs(t, o); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("gives no pose pairs")));
  for (const bool all_pairs : {true, false}) {
    o.all_pairs = all_pairs;
    for (const double delta : {1e30, 1.8446744073709552e19, 1e19, 11.0, 10.0}) {
      o.delta = delta;
      EXPECT_THAT([&] { rpe_pairs(t, o); },
                  ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("gives no pose pairs")))
          << delta << (all_pairs ? " all pairs" : "");
    }
    o.delta = 9.0;
    EXPECT_EQ(rpe_pairs(t, o), (Pairs{{0, 9}}));
  }
}

TEST(RpePairs, MetresAllPairsTakeTheFirstClosestPose) {
  // evo: for each i the first j of least |path(i → j) − delta| (np.argmin). Path from pose 0:
  // 0, 1, 1, 1, 3 m. With delta 1.05 m poses 1, 2, 3 are equally close (0.05 m): j = 1, not the
  // last pose before the path passes the delta.
  const PoseTrajectory est = along_x({0, 1, 1, 1, 3});
  RpeOptions o;
  o.delta = 1.05;
  o.unit = RpeUnit::kMeters;
  o.all_pairs = true;
  EXPECT_EQ(rpe_pairs(est, o), (Pairs{{0, 1}}));
  // Against a reference that moves on while the estimate stands: pair (0, 1) has no error, the
  // pair (0, 3) would have 0.4 m.
  const RpeResult r = compute_rpe(along_x({0, 1, 1.2, 1.4, 3}), est, o);
  EXPECT_EQ(r.pairs, (Pairs{{0, 1}}));
  EXPECT_EQ(r.translation.max, 0.0);
  // Equally close below and above the delta (0.5 m each side, 1 and 2 m), with stretches of
  // standing still on both sides: the lowest index wins.
  o.delta = 1.5;
  o.rel_tol = 0.5;
  EXPECT_EQ(rpe_pairs(along_x({0, 1, 1, 2, 2}), o), (Pairs{{0, 1}, {1, 3}, {2, 3}}));
  EXPECT_EQ(rpe_pairs(along_x({0, 1, 2}), o), (Pairs{{0, 1}, {1, 2}}));
}

TEST(ComputeRpe, ZeroForARigidlyMovedEstimateAndScaleShowsUp) {
  const PoseTrajectory ref = test::random_walk(60, 12);
  const PoseTrajectory moved =
      test::transformed(ref, rotation_from_rpy(0.4, 0.1, -2.0), Eigen::Vector3d(5, 6, 7));
  RpeOptions o;
  o.delta = 4;
  const RpeResult r = compute_rpe(ref, moved, o);
  EXPECT_EQ(r.pairs.size(), 14u);
  EXPECT_LT(r.translation.max, 1e-10);
  EXPECT_LT(r.rotation.max, 1e-12);

  // Estimate at twice the scale along a line: every 10 m reference step is 20 m estimated, the
  // relative error is 10 m; pairs along the estimate come every 5 poses, along the reference 10.
  const PoseTrajectory line = test::straight_line(41);
  const PoseTrajectory doubled =
      test::transformed(line, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 2.0);
  o.delta = 10.0;
  o.unit = RpeUnit::kMeters;
  const RpeResult from_est = compute_rpe(line, doubled, o);
  EXPECT_EQ(from_est.pairs.front(), (std::pair<std::size_t, std::size_t>{5, 10}));
  EXPECT_NEAR(from_est.translation.mean, 5.0, 1e-12);
  o.pairs_from = RpePairsFrom::kReference;
  const RpeResult from_ref = compute_rpe(line, doubled, o);
  EXPECT_EQ(from_ref.pairs, (Pairs{{10, 20}, {20, 30}, {30, 40}}));
  EXPECT_NEAR(from_ref.translation.rmse, 10.0, 1e-12);
  EXPECT_EQ(parse_rpe_unit("m"), RpeUnit::kMeters);
  EXPECT_EQ(parse_rpe_pairs("reference"), RpePairsFrom::kReference);
  EXPECT_THROW(parse_rpe_unit("km"), ConfigError);
}

TEST(TransposeInverse, EqualsTheInverseForRotationsAndDiffersOtherwise) {
  const PoseTrajectory t = test::random_walk(2, 13);
  EXPECT_LT((transpose_inverse(t.T_w_b[1]) * t.T_w_b[1] - Eigen::Matrix4d::Identity()).norm(),
            1e-14);
  Eigen::Matrix4d skewed = t.T_w_b[1];
  skewed(0, 0) += 1e-6;  // as printed KITTI rotations: not exactly orthonormal
  EXPECT_GT((transpose_inverse(skewed) - skewed.inverse()).norm(), 1e-7);
}

}  // namespace
}  // namespace lpvimo

// The ground-truth epipolar check of lpvimo_track (examples/lpvimo_track/true_epipolar_error.hpp).
#include "true_epipolar_error.hpp"

#include <gtest/gtest.h>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

Eigen::Vector2d project(const SE3& T_w_c, const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p_c = T_w_c.inverse() * p_w;
  return p_c.head<2>() / p_c.z();
}

TEST(TrueEpipolarError, FixedPointsLieOnTheirLinesAndAShiftAcrossTheLineIsMeasured) {
  const SE3 T_w_c1(so3_exp(Eigen::Vector3d(0.02, -0.05, 0.1)), Eigen::Vector3d(0.3, -0.1, 1.2));
  const SE3 T_w_c2(so3_exp(Eigen::Vector3d(-0.03, 0.04, 0.12)), Eigen::Vector3d(0.42, -0.05, 1.18));
  const SE3 T_c1_c2 = T_w_c1.inverse() * T_w_c2;
  for (const Eigen::Vector3d& p_w :
       {Eigen::Vector3d(2.0, 0.5, 6.0), Eigen::Vector3d(-1.0, 1.5, 9.0),
        Eigen::Vector3d(0.5, -0.8, 4.0)}) {
    const Eigen::Vector2d x1 = project(T_w_c1, p_w), x2 = project(T_w_c2, p_w);
    const auto d = lpvimo_track::epipolar_distance(T_c1_c2, x1, x2);
    ASSERT_TRUE(d.has_value());
    EXPECT_LT(*d, 1e-12);
    // Moved along the line the distance stays 0; moved across it by 0.01 it reads 0.01.
    const Eigen::Vector3d l =
        T_c1_c2.rotation().transpose() * x1.homogeneous().cross(T_c1_c2.translation());
    const Eigen::Vector2d across = l.head<2>().normalized(), along(-across.y(), across.x());
    EXPECT_NEAR(*lpvimo_track::epipolar_distance(T_c1_c2, x1, x2 + 0.01 * across), 0.01, 1e-12);
    EXPECT_LT(*lpvimo_track::epipolar_distance(T_c1_c2, x1, x2 + 0.01 * along), 1e-12);
  }
  // A pure rotation has no epipolar line.
  EXPECT_FALSE(lpvimo_track::epipolar_distance(
      SE3(so3_exp(Eigen::Vector3d(0, 0.1, 0)), Eigen::Vector3d::Zero()), Eigen::Vector2d(0.1, 0),
      Eigen::Vector2d(0.2, 0)));
}

TEST(TrueEpipolarError, BodyPoseIsInterpolatedInsideTheGroundTruthOnly) {
  std::vector<GroundTruthSample> gt(2);
  gt[0].state.t_ns = 1'000'000'000;
  gt[1].state.t_ns = 2'000'000'000;
  gt[1].state.p_w_b = Eigen::Vector3d(2.0, 0.0, -1.0);
  gt[1].state.q_w_b = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, 0, 0.4)));
  const auto mid = lpvimo_track::true_body_pose(gt, 1'250'000'000);
  ASSERT_TRUE(mid.has_value());
  EXPECT_LT((mid->translation() - Eigen::Vector3d(0.5, 0.0, -0.25)).norm(), 1e-12);
  EXPECT_LT((so3_log(mid->rotation()) - Eigen::Vector3d(0, 0, 0.1)).norm(), 1e-12);
  EXPECT_FALSE(lpvimo_track::true_body_pose(gt, 999'999'999).has_value());
  EXPECT_FALSE(lpvimo_track::true_body_pose(gt, 2'000'000'001).has_value());
  EXPECT_TRUE(lpvimo_track::true_body_pose(gt, 2'000'000'000).has_value());
}

}  // namespace
}  // namespace lpvimo

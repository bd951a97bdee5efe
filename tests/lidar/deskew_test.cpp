#include "lpvimo/lidar/deskew.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "ray_caster.hpp"

namespace lpvimo {
namespace {

// Body moving at 2 m/s forward, 1 m/s sideways, yawing at 1.5 rad/s and rolling slightly; the
// LiDAR mounted with a non-trivial extrinsic T_b_l.
struct MovingRig {
  Eigen::Vector3d omega_b{0.1, -0.05, 1.5};
  Eigen::Vector3d v_b{2.0, 1.0, 0.1};
  SE3 T_b_l{rotation_from_rpy(0.02, -0.03, 0.5), Eigen::Vector3d(0.3, -0.1, 0.4)};
  SE3 T_w_b0{rotation_from_rpy(0.0, 0.0, 0.3), Eigen::Vector3d(1.0, 0.5, 0.0)};

  test::SimScan scan() const {
    const auto T_w_b = test::constant_twist(T_w_b0, omega_b, v_b);
    return test::simulate_scan(test::room_scene(), test::vlp16(),
                               [&](double t) { return T_w_b(t) * T_b_l; });
  }
  // Error of each point against its true surface point seen from the LiDAR at the stamp.
  double max_error_m(const LidarScan& scan, const std::vector<Eigen::Vector3d>& hits_w) const {
    const SE3 T_l0_w = (T_w_b0 * T_b_l).inverse();
    double worst = 0.0;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const LidarPoint& p = scan.points[i];
      worst = std::max(worst, (Eigen::Vector3d(p.x, p.y, p.z) - T_l0_w * hits_w[i]).norm());
    }
    return worst;
  }
};

TEST(Deskew, MovesEveryPointToTheStampPoseRotationAndTranslation) {
  const MovingRig rig;
  test::SimScan sim = rig.scan();
  ASSERT_GT(sim.scan.points.size(), 20000u);
  const double before = rig.max_error_m(sim.scan, sim.hits_w);
  const DeskewStats stats =
      deskew_scan(sim.scan, ConstantTwistMotion(rig.omega_b, rig.v_b), rig.T_b_l);
  EXPECT_TRUE(stats.deskewed);
  EXPECT_EQ(stats.motion_queries, 1800u);  // one per firing, not one per point
  EXPECT_NEAR(stats.max_time_s, 0.1 * 1799 / 1800, 1e-6);
  const double after = rig.max_error_m(sim.scan, sim.hits_w);
  EXPECT_GT(before, 1.0);  // 0.15 rad of yaw over a sweep moves far points by metres
  EXPECT_LT(after, 1e-4);  // float storage only
}

// A cloud stored beam after beam (an Ouster's rows) changes time at every point: the motion is
// still queried once per firing, and the points move exactly as in firing order.
TEST(Deskew, PointsOutOfFiringOrderQueryTheMotionOncePerFiring) {
  const MovingRig rig;
  test::SimScan sim = rig.scan();
  LidarScan by_ring = sim.scan;
  std::stable_sort(by_ring.points.begin(), by_ring.points.end(),
                   [](const LidarPoint& a, const LidarPoint& b) { return a.ring < b.ring; });
  ASSERT_NE(by_ring.points[0].time, by_ring.points[1].time);  // a new time at every point
  const ConstantTwistMotion motion(rig.omega_b, rig.v_b);
  const DeskewStats stats = deskew_scan(by_ring, motion, rig.T_b_l);
  EXPECT_EQ(stats.motion_queries, 1800u);
  deskew_scan(sim.scan, motion, rig.T_b_l);
  std::stable_sort(sim.scan.points.begin(), sim.scan.points.end(),
                   [](const LidarPoint& a, const LidarPoint& b) { return a.ring < b.ring; });
  for (std::size_t i = 0; i < by_ring.points.size(); ++i) {
    ASSERT_EQ(by_ring.points[i].x, sim.scan.points[i].x) << i;
    ASSERT_EQ(by_ring.points[i].z, sim.scan.points[i].z) << i;
  }
}

TEST(Deskew, RotationOnlyIsNotEnough) {
  // LIO-SAM deskews rotation only: with 2 m/s of translation that leaves ~0.2 m of error.
  const MovingRig rig;
  test::SimScan sim = rig.scan();
  deskew_scan(sim.scan, ConstantTwistMotion(rig.omega_b, Eigen::Vector3d::Zero()), rig.T_b_l);
  EXPECT_GT(rig.max_error_m(sim.scan, sim.hits_w), 0.15);
}

TEST(Deskew, ScanWithoutTimeIsLeftUnchanged) {
  const MovingRig rig;
  test::SimScan sim = rig.scan();
  sim.scan.has_time = false;
  const LidarScan before = sim.scan;
  const DeskewStats stats =
      deskew_scan(sim.scan, ConstantTwistMotion(rig.omega_b, rig.v_b), rig.T_b_l);
  EXPECT_FALSE(stats.deskewed);
  ASSERT_EQ(sim.scan.points.size(), before.points.size());
  EXPECT_EQ(sim.scan.points[100].x, before.points[100].x);
}

TEST(Deskew, SampledMotionAtImuRateMatchesTheExactMotion) {
  // What the Estimator feeds: poses propagated at 200 Hz covering the sweep (one sample short of
  // its end, so the last 5 ms are extrapolated).
  const MovingRig rig;
  const ConstantTwistMotion exact(rig.omega_b, rig.v_b);
  std::vector<double> t_s;
  std::vector<SE3> poses;
  for (int k = 0; k <= 19; ++k) {
    t_s.push_back(0.005 * k);
    poses.push_back(exact.T_start_t(0.005 * k));
  }
  test::SimScan sim = rig.scan();
  deskew_scan(sim.scan, SampledMotion(t_s, poses), rig.T_b_l);
  EXPECT_LT(rig.max_error_m(sim.scan, sim.hits_w), 1e-4);
  EXPECT_THROW(SampledMotion({0.0}, {SE3()}), InputError);
  EXPECT_THROW(SampledMotion({0.0, 0.0}, {SE3(), SE3()}), InputError);
  EXPECT_THROW(SampledMotion({0.0, 0.1}, {SE3()}), InputError);
}

TEST(Deskew, ConstantTwistStartsAtIdentity) {
  const ConstantTwistMotion motion({0.1, 0.2, 0.3}, {1.0, 2.0, 3.0});
  EXPECT_LT(motion.T_start_t(0.0).log().norm(), 1e-15);
  const SE3 T = motion.T_start_t(0.5);
  EXPECT_LT((T.translation() - Eigen::Vector3d(0.5, 1.0, 1.5)).norm(), 1e-12);
  EXPECT_LT((quat_log(T.quaternion()) - Eigen::Vector3d(0.05, 0.1, 0.15)).norm(), 1e-12);
}

}  // namespace
}  // namespace lpvimo

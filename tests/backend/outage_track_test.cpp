// OutageTrack (src/backend/outage_track.hpp): the body followed through an IMU outage by its
// scans alone, deskewed and predicted at the track's own velocity and rate.
#include "outage_track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "outage_test_scenes.hpp"

namespace lpvimo {
namespace {

using test::kBeforeNs;

constexpr double kSpeedMps = 0.5;
// A turn of 1.2 rad (69°) between 1.2 s and 2.0 s, its rate 3·sin²(π·(t − 1.2)/0.8) rad/s: up
// to 3 rad/s and 12 rad/s², as a cart turns on the spot at a corner of scene d.
constexpr double kTurnStartS = 1.2, kTurnS = 0.8, kPeakRateRadps = 3.0;
constexpr double kTurnRad = 0.5 * kPeakRateRadps * kTurnS;

double turn_rate(double t_s) {
  if (t_s < kTurnStartS || t_s > kTurnStartS + kTurnS) return 0.0;
  const double s = std::sin(M_PI * (t_s - kTurnStartS) / kTurnS);
  return kPeakRateRadps * s * s;
}

// The true body pose at t: driving at 0.5 m/s along its heading (0.2 rad at t = 1 s), through
// the turn (integrated in 1 ms steps, midpoint rule).
SE3 true_pose(double t_s) {
  const double kStepS = 1e-3;
  double yaw = 0.2;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (double t = 1.0; t < t_s - 0.5 * kStepS; t += kStepS) {
    const double mid_yaw = yaw + 0.5 * kStepS * turn_rate(t);
    p += kSpeedMps * kStepS * Eigen::Vector3d(std::cos(mid_yaw), std::sin(mid_yaw), 0.0);
    yaw += kStepS * turn_rate(t + 0.5 * kStepS);
  }
  return SE3(rotation_from_rpy(0.0, 0.0, yaw), p);
}

// A moving sweep from t_s: each beam fired from the pose at its own time.
LidarScan moving_scan(const test::SimScene& scene, double t_s, unsigned seed) {
  return test::simulate_scan(
             scene, test::vlp16(), [t_s](double dt) { return true_pose(t_s + dt); }, s_to_ns(t_s),
             0.01, seed)
      .scan;
}

struct Tracked {
  test::MappedFrontend f;
  OutageTrack track;
  explicit Tracked(const test::SimScene& scene = test::room_scene()) : f(scene) {
    f.before.v_w = kSpeedMps * Eigen::Vector3d(std::cos(0.2), std::sin(0.2), 0.0);
    track.start(f.before);
  }
  std::optional<OutagePlacement> step(double t_s,
                                      const test::SimScene& scene = test::room_scene()) {
    return track.step(f.lidar, moving_scan(scene, t_s, static_cast<unsigned>(t_s * 100)), 0.1, {},
                      30.0);
  }
};

// Through the turn and 2 s of outage every scan is placed: within 10 cm and 4° in the turn
// (each sweep deskewed at the mean rate of the 0.2 s before it, which lags the turn's
// acceleration), and on the true pose and velocity after it. With the rate at 0 (the heading
// held, no rotation in the deskew) the turn's scans were placed up to 4.6° off.
TEST(OutageTrack, FollowsATurnThroughTheOutage) {
  Tracked t;
  for (int k = 1; k <= 20; ++k) {
    const double t_s = 1.0 + 0.1 * k;
    const std::optional<OutagePlacement> placed = t.step(t_s);
    ASSERT_TRUE(placed.has_value()) << "at " << t_s << " s: " << t.track.lost_reason();
    const SE3 truth = true_pose(t_s);
    EXPECT_LT((placed->state.p_w_b - truth.translation()).norm(), 0.1) << "at " << t_s << " s";
    EXPECT_LT(so3_log(truth.rotation().transpose() * placed->state.R_w_b()).norm(), 0.07)
        << "at " << t_s << " s";
  }
  EXPECT_EQ(t.track.steps(), 20u);
  EXPECT_FALSE(t.track.lost());
  const NavState& end = t.track.newest();
  const SE3 truth = true_pose(3.0);
  EXPECT_LT((end.p_w_b - truth.translation()).norm(), 0.02);
  EXPECT_LT(so3_log(truth.rotation().transpose() * end.R_w_b()).norm(), 0.01);
  const double yaw_end = 0.2 + kTurnRad;
  const Eigen::Vector3d v_true =
      kSpeedMps * Eigen::Vector3d(std::cos(yaw_end), std::sin(yaw_end), 0.0);
  EXPECT_LT((end.v_w - v_true).norm(), 0.05);
}

// After a LiDAR gap of more than kMaxStepGapS the next scan is searched for again.
TEST(OutageTrack, SearchesAfterALidarGap) {
  Tracked t;
  ASSERT_TRUE(t.step(1.1));
  ASSERT_TRUE(t.step(1.2));
  EXPECT_FALSE(t.track.can_step_to(s_to_ns(2.0)));
  ASSERT_TRUE(t.step(2.0)) << t.track.lost_reason();
  EXPECT_EQ(t.track.searches(), 2u);
  EXPECT_LT((t.track.newest().p_w_b - true_pose(2.0).translation()).norm(), 0.05);
}

// A speed beyond the bound (0.5 m/s against 0.1 m/s) ends the track, and says so.
TEST(OutageTrack, IsLostBeyondTheSpeedBound) {
  Tracked t;
  ASSERT_TRUE(t.step(1.1));
  EXPECT_FALSE(t.track.step(t.f.lidar, moving_scan(test::room_scene(), 1.2, 3), 0.1, {}, 0.1));
  EXPECT_TRUE(t.track.lost());
  EXPECT_NE(t.track.lost_reason().find("exceeds the bound"), std::string::npos)
      << t.track.lost_reason();
}

// In a hall that looks the same turned by 180°, the first scan's search is ambiguous: the track
// is lost and says why, and takes no further scans.
TEST(OutageTrack, IsLostInAnAmbiguousPlace) {
  Tracked t(test::symmetric_hall());
  EXPECT_FALSE(t.step(1.1, test::symmetric_hall()));
  EXPECT_TRUE(t.track.lost());
  EXPECT_NE(t.track.lost_reason().find("ambiguous"), std::string::npos) << t.track.lost_reason();
  EXPECT_FALSE(t.step(1.2, test::symmetric_hall()));
  EXPECT_FALSE(t.track.has_poses());
}

// A restart that reset a diverged bias hands the track the reset biases: the track's poses and
// its anchor carry them, so the next step (the first scan after the outage, deskewed with the
// IMU) uses them, and the track still counts as started at its last good state.
TEST(OutageTrack, TakesTheBiasesARestartReset) {
  Tracked t;
  t.f.before.b_a = Eigen::Vector3d(5.0, 0.0, 0.0);
  t.f.before.b_g = Eigen::Vector3d(0.0, 0.0, 1.0);
  t.track.start(t.f.before);
  ASSERT_TRUE(t.step(1.1));
  ASSERT_TRUE(t.step(1.2));
  EXPECT_EQ(t.track.newest().b_a, t.f.before.b_a);
  const Eigen::Vector3d b_a(0.01, 0.02, 0.03), b_g(0.001, 0.002, 0.003);
  t.track.set_biases(b_a, b_g);
  EXPECT_TRUE(t.track.started_at(t.f.before.t_ns));
  EXPECT_EQ(t.track.newest().b_a, b_a);
  EXPECT_EQ(t.track.newest().b_g, b_g);
  const std::optional<OutagePlacement> placed = t.step(1.3);
  ASSERT_TRUE(placed) << t.track.lost_reason();
  EXPECT_EQ(placed->state.b_a, b_a);
  EXPECT_EQ(placed->state.b_g, b_g);
  EXPECT_LT((placed->state.p_w_b - true_pose(1.3).translation()).norm(), 0.05);
}

}  // namespace
}  // namespace lpvimo

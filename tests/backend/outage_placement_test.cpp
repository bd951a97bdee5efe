// place_after_outage (src/backend/outage_placement.hpp): the first scan after an IMU outage is
// placed in the map from a guess that knows nothing of the turn made during the outage.
#include "outage_placement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "../lidar/ray_caster.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

constexpr TimeNs kBeforeNs = 1'000'000'000;  // the last good state
constexpr TimeNs kScanNs = 3'000'000'000;    // the first scan after a 2 s outage

LidarFrontendConfig vlp16_frontend() {
  LidarFrontendConfig c;
  const test::BeamPattern beams = test::vlp16();
  c.preprocess.num_rings = beams.rings;
  c.preprocess.min_elevation_deg = beams.min_elevation_deg;
  c.preprocess.max_elevation_deg = beams.max_elevation_deg;
  return c;
}

// A scan of `scene` from T_w_b, without per-point times (no deskew: the scan is static).
LidarScan scan_of(const test::SimScene& scene, const SE3& T_w_b, TimeNs t_ns, unsigned seed) {
  LidarScan scan = test::simulate_scan(
                       scene, test::vlp16(), [&](double) { return T_w_b; }, t_ns, 0.01, seed)
                       .scan;
  scan.has_time = false;
  return scan;
}
LidarScan room_scan(const SE3& T_w_b, TimeNs t_ns, unsigned seed) {
  return scan_of(test::room_scene(), T_w_b, t_ns, seed);
}

// A bare 20 m × 12 m hall: seen from near its centre, turned by 180° it looks the same.
test::SimScene symmetric_hall() {
  test::SimScene s;
  s.boxes.push_back({{-10, -6, -1.5}, {10, 6, 4.5}});
  return s;
}

struct Fixture {
  LidarFrontend lidar{vlp16_frontend(), SE3(), PropagationParams()};
  NavState before;

  explicit Fixture(const test::SimScene& scene = test::room_scene()) {
    before.t_ns = kBeforeNs;
    before.q_w_b = Eigen::Quaterniond(rotation_from_rpy(0.0, 0.0, 0.2));
    before.p_w_b = Eigen::Vector3d(0.0, 0.0, 0.0);
    before.v_w = Eigen::Vector3d(0.5, 0.0, 0.0);
    LidarHealth health;
    ScanTiming timing;
    const ScanFeatures first = lidar.features(scan_of(scene, before.T_w_b(), kBeforeNs, 3), 0.1,
                                              before, {}, health, timing);
    lidar.add_keyframe(before.T_w_b(), first);
  }

  // The constant-velocity guess at the scan: the old heading, 0.5 m/s along x for 2 s.
  NavState guess() const {
    NavState g = before;
    g.t_ns = kScanNs;
    g.p_w_b += g.v_w * 2.0;
    return g;
  }
};

// The platform turned by 90° during the outage and drove 1.2 m along x and 0.8 m along y,
// not the guess's 1 m along x.
TEST(OutagePlacement, FindsAPoseTurnedBy90DegreesDuringTheOutage) {
  Fixture f;
  const SE3 truth(rotation_from_rpy(0.0, 0.0, 0.2 + M_PI / 2), Eigen::Vector3d(1.2, 0.8, 0.0));
  const std::optional<OutagePlacement> placed =
      place_after_outage(f.lidar, room_scan(truth, kScanNs, 5), 0.1, {}, f.guess(), f.before, 30.0);
  ASSERT_TRUE(placed.has_value());
  EXPECT_LT((placed->state.p_w_b - truth.translation()).norm(), 0.03);
  EXPECT_LT(so3_log(truth.rotation().transpose() * placed->state.R_w_b()).norm(), 0.005);
  // The mean velocity through the 2 s outage.
  EXPECT_LT((placed->state.v_w - (placed->state.p_w_b - f.before.p_w_b) / 2.0).norm(), 1e-12);
  EXPECT_EQ(placed->state.t_ns, kScanNs);
  EXPECT_TRUE(placed->reg.ok());
}

// A stop inside the outage: 0.5 m/s before it, 0.2 m covered in its 2 s. The velocity is the
// mean, 0.1 m/s forward; a constant-acceleration extrapolation 2·Δp/Δt − v_before would have
// said 0.3 m/s backwards.
TEST(OutagePlacement, AStopInsideTheOutageGivesAForwardVelocity) {
  Fixture f;
  const SE3 truth(rotation_from_rpy(0.0, 0.0, 0.2), Eigen::Vector3d(0.2, 0.0, 0.0));
  const std::optional<OutagePlacement> placed =
      place_after_outage(f.lidar, room_scan(truth, kScanNs, 5), 0.1, {}, f.guess(), f.before, 30.0);
  ASSERT_TRUE(placed.has_value());
  EXPECT_NEAR(placed->state.v_w.x(), 0.1, 0.02);
  EXPECT_NEAR(placed->state.v_w.y(), 0.0, 0.02);
}

// In a place that looks the same turned by 180° both poses register equally well: the placement
// says so (runner_up_ratio, reported in Health::last_event). In the room the turned pose stands
// out.
TEST(OutagePlacement, ReportsAnAmbiguousPlace) {
  Fixture hall(symmetric_hall());
  const SE3 truth(rotation_from_rpy(0.0, 0.0, 0.2), Eigen::Vector3d(1.0, 0.0, 0.0));
  const std::optional<OutagePlacement> in_hall =
      place_after_outage(hall.lidar, scan_of(symmetric_hall(), truth, kScanNs, 5), 0.1, {},
                         hall.guess(), hall.before, 30.0);
  ASSERT_TRUE(in_hall.has_value());
  EXPECT_GE(in_hall->runner_up_ratio, kAmbiguousInlierRatio);
  Fixture room;
  const std::optional<OutagePlacement> in_room = place_after_outage(
      room.lidar, room_scan(truth, kScanNs, 5), 0.1, {}, room.guess(), room.before, 30.0);
  ASSERT_TRUE(in_room.has_value());
  EXPECT_LT(in_room->runner_up_ratio, kAmbiguousInlierRatio);
}

TEST(OutagePlacement, NothingWithoutAMapOrBeyondTheSpeedBound) {
  Fixture f;
  const SE3 truth(rotation_from_rpy(0.0, 0.0, 0.2), Eigen::Vector3d(1.0, 0.0, 0.0));
  const LidarScan scan = room_scan(truth, kScanNs, 5);
  // 1 m in 2 s is a mean speed of 0.5 m/s: beyond a bound of 0.1 m/s.
  EXPECT_FALSE(place_after_outage(f.lidar, scan, 0.1, {}, f.guess(), f.before, 0.1));
  const LidarFrontend empty(vlp16_frontend(), SE3(), PropagationParams());
  EXPECT_FALSE(place_after_outage(empty, scan, 0.1, {}, f.guess(), f.before, 30.0));
  EXPECT_TRUE(place_after_outage(f.lidar, scan, 0.1, {}, f.guess(), f.before, 30.0));
}

}  // namespace
}  // namespace lpvimo

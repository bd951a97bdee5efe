// place_after_outage (src/backend/outage_placement.hpp): the first scan after an IMU outage is
// placed in the map from a guess that knows nothing of the turn made during the outage.
#include "outage_placement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "outage_test_scenes.hpp"

namespace lpvimo {
namespace {

constexpr TimeNs kScanNs = 3'000'000'000;  // the first scan after a 2 s outage
using test::room_scan;
using test::scan_of;
using test::symmetric_hall;

struct Fixture : test::MappedFrontend {
  using MappedFrontend::MappedFrontend;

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

// A sparse scan (2 of the 16 rings), with fewer features than the thinned first pass needs,
// has every hypothesis registered on all of its features, and is placed through the turn.
TEST(OutagePlacement, PlacesASparseScanOnAllItsFeatures) {
  Fixture f;
  const SE3 truth(rotation_from_rpy(0.0, 0.0, 0.2 + M_PI / 2), Eigen::Vector3d(1.2, 0.8, 0.0));
  LidarScan scan = room_scan(truth, kScanNs, 5);
  scan.points.erase(std::remove_if(scan.points.begin(), scan.points.end(),
                                   [](const LidarPoint& p) { return p.ring % 8 != 0; }),
                    scan.points.end());
  LidarHealth health;
  ScanTiming timing;
  const ScanFeatures features = f.lidar.features(scan, 0.1, f.guess(), {}, health, timing);
  ASSERT_LT(features.edges.size() + features.planes.size(), 800u);  // not thinned
  const std::optional<OutagePlacement> placed =
      place_after_outage(f.lidar, scan, 0.1, {}, f.guess(), f.before, 30.0);
  ASSERT_TRUE(placed.has_value());
  EXPECT_LT((placed->state.p_w_b - truth.translation()).norm(), 0.05);
  EXPECT_LT(so3_log(truth.rotation().transpose() * placed->state.R_w_b()).norm(), 0.01);
}

TEST(OutagePlacement, NothingWithoutAMapOrBeyondTheSpeedBound) {
  Fixture f;
  const SE3 truth(rotation_from_rpy(0.0, 0.0, 0.2), Eigen::Vector3d(1.0, 0.0, 0.0));
  const LidarScan scan = room_scan(truth, kScanNs, 5);
  // 1 m in 2 s is a mean speed of 0.5 m/s: beyond a bound of 0.1 m/s.
  EXPECT_FALSE(place_after_outage(f.lidar, scan, 0.1, {}, f.guess(), f.before, 0.1));
  const LidarFrontend empty(test::vlp16_frontend(), SE3(), PropagationParams());
  EXPECT_FALSE(place_after_outage(empty, scan, 0.1, {}, f.guess(), f.before, 30.0));
  EXPECT_TRUE(place_after_outage(f.lidar, scan, 0.1, {}, f.guess(), f.before, 30.0));
}

}  // namespace
}  // namespace lpvimo

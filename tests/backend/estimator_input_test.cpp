// The Estimator's boundary against bad stamps and empty content: each case is rejected or
// contained with a counted reason, and the stream goes on.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "estimator_harness.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "lpvimo/sim/scenes.hpp"

namespace lpvimo {
namespace {

using test::accounted;

constexpr TimeNs kImuPeriodNs = 5'000'000;  // 200 Hz

// An IMU at rest, level.
ImuSample rest_sample(TimeNs t_ns) {
  ImuSample s;
  s.t_ns = t_ns;
  s.acc_mps2 = {0.0, 0.0, 9.81};
  return s;
}

// Feeds rest samples over [t_begin, t_end) and returns how many were accepted.
int feed_rest(Estimator& est, TimeNs t_begin, TimeNs t_end) {
  int accepted = 0;
  for (TimeNs t = t_begin; t < t_end; t += kImuPeriodNs) {
    accepted += est.add_imu(rest_sample(t)) == MessageStatus::kAccepted;
  }
  return accepted;
}

DatasetCalib simulated_calib() {
  SimulationConfig sim = SimulationConfig::defaults();
  return SceneSimulator(make_scene('a'), sim).calib();
}

// The IMU alone, states on the 5 Hz clock.
EstimatorConfig imu_only_config() {
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
  cfg.use_camera = false;
  return cfg;
}

// configs/liomo.yaml without the LiDAR, fed 3 s of rest from t0.
std::unique_ptr<Estimator> liomo_without_lidar_at_rest(const DatasetCalib& calib, TimeNs t0) {
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/liomo.yaml");
  cfg.use_lidar = false;
  auto est = std::make_unique<Estimator>(cfg, calib);
  feed_rest(*est, t0, t0 + s_to_ns(3.0));
  return est;
}

// One sample stamped far ahead (a corrupt clock value) is held until the next sample shows the
// stream did not follow it; then it is rejected and the stream goes on. Accepted, it used to
// reject every later sample as going back (and tick the state clock through the whole gap).
TEST(EstimatorInput, AStrayFutureImuStampIsRejectedAndTheStreamGoesOn) {
  Estimator est(imu_only_config(), simulated_calib());
  const TimeNs t0 = 1'000'000'000;
  int genuine = feed_rest(est, t0, t0 + s_to_ns(3.0));
  EXPECT_EQ(est.add_imu(rest_sample(t0 + s_to_ns(10'000.0))), MessageStatus::kAccepted);  // held
  genuine += feed_rest(est, t0 + s_to_ns(3.0), t0 + s_to_ns(5.0));
  est.flush();
  const Health& h = est.health();
  EXPECT_EQ(h.imu.rejected_invalid, 1u);
  EXPECT_NE(h.imu.last_error.find("jumped ahead"), std::string::npos) << h.imu.last_error;
  EXPECT_EQ(h.imu.used, static_cast<std::uint64_t>(genuine));
  EXPECT_EQ(h.imu.received, accounted(h.imu));
  EXPECT_EQ(h.imu_gaps, 0u);
  EXPECT_EQ(h.reinitializations, 0u) << h.last_event;
  const std::optional<StateEstimate> s = est.latest_state();
  ASSERT_TRUE(s.has_value());
  EXPECT_GT(s->state.t_ns, t0 + s_to_ns(4.9));
}

// A stamp near the int64 limits used to overflow the state clock: a stray first stamp of
// −9.2·10¹⁸ ns made it tick 50 ms at a time towards the real stream (hours of work), a stray
// last one made it wrap around. Such stamps, and values beyond any IMU's range, are invalid.
TEST(EstimatorInput, StampsNearTheInt64LimitsAndImpossibleValuesAreRejected) {
  Estimator est(imu_only_config(), simulated_calib());
  EXPECT_EQ(est.add_imu(rest_sample(-9'223'372'036'854'775'000)), MessageStatus::kRejectedInvalid);
  EXPECT_NE(est.health().imu.last_error.find("2^62"), std::string::npos)
      << est.health().imu.last_error;
  const TimeNs t0 = 12'000'000'000;
  int genuine = feed_rest(est, t0, t0 + s_to_ns(2.0));
  ImuSample wild = rest_sample(t0 + s_to_ns(2.0));
  wild.gyro_radps.x() = 1e308;
  EXPECT_EQ(est.add_imu(wild), MessageStatus::kRejectedInvalid);
  genuine += feed_rest(est, t0 + s_to_ns(2.0), t0 + s_to_ns(3.0));
  EXPECT_EQ(est.add_imu(rest_sample(9'223'372'036'854'775'000)), MessageStatus::kRejectedInvalid);
  est.flush();
  const Health& h = est.health();
  EXPECT_EQ(h.imu.rejected_invalid, 3u);
  EXPECT_EQ(h.imu.used, static_cast<std::uint64_t>(genuine));
  EXPECT_EQ(h.reinitializations, 0u) << h.last_event;
  const std::optional<StateEstimate> s = est.latest_state();
  ASSERT_TRUE(s.has_value());
  EXPECT_GT(s->state.t_ns, t0 + s_to_ns(2.9));
}

// Messages waiting when an IMU outage restarts the window used to vanish from the health
// report: a camera frame that predated the restart state was counted nowhere (received 1, every
// counter 0). Found by fuzzing the API; now it is skipped ("lost to a restart").
TEST(EstimatorInput, MessagesWaitingAtAnOutageRestartAreAccountedFor) {
  const DatasetCalib calib = simulated_calib();
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/lpvimo.yaml");
  cfg.use_lidar = false;
  Estimator est(cfg, calib);
  const TimeNs t0 = 1'000'000'000;
  feed_rest(est, t0, t0 + s_to_ns(3.0));
  const TimeNs newest = t0 + s_to_ns(3.0) - kImuPeriodNs;
  CameraFrame frame;
  frame.t_ns = newest - s_to_ns(calib.cam->base.time_offset_s);
  frame.image = ImageU8(calib.cam->width, calib.cam->height, 1);
  std::uint32_t noise = 1;
  for (auto& px : frame.image.data) px = static_cast<std::uint8_t>((noise *= 1664525u) >> 24);
  EXPECT_EQ(est.add_polarization_image(frame), MessageStatus::kAccepted);
  for (TimeNs t = newest - s_to_ns(0.1); t <= newest; t += s_to_ns(0.02)) {
    FlowSample f;
    f.t_ns = t - s_to_ns(calib.flow->base.time_offset_s);
    f.angular = calib.flow->angular;
    f.height_m = 1.0;
    f.quality = 200;
    est.add_optical_flow(f);
    est.add_magnetometer({t - s_to_ns(calib.mag->base.time_offset_s), {20.0, 0.0, -40.0}});
  }
  feed_rest(est, newest + s_to_ns(1.0), newest + s_to_ns(3.0));  // after a 1 s outage
  est.flush();
  const Health& h = est.health();
  EXPECT_EQ(h.reinitializations, 1u) << h.last_event;
  for (const auto& [name, sensor] : {std::pair{"camera", &h.camera},
                                     {"flow", &h.flow},
                                     {"magnetometer", &h.mag},
                                     {"imu", &h.imu}}) {
    EXPECT_EQ(sensor->received, accounted(*sensor)) << name;
  }
  EXPECT_EQ(h.camera.received, 1u);
}

// An IMU outage under a moving LiDAR platform: each scan inside it used to restart the window
// (31 restarts for 0.5 s on scene a, the run ending at 1.66 m/s against the true 1.0; found by
// fuzzing the API). The scans inside extend the outage track and the first one after it
// restarts the window once (the longer outages: estimator_outage_test.cpp).
TEST(EstimatorInput, AnImuOutageUnderTheLidarRestartsOnce) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 8.0;
  SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(EstimatorConfig::load_file("configs/lio.yaml"), simulator.calib());
  test::ImuOutage feed(est, simulator.calib(), 3.0, 3.5);
  simulator.run(feed);
  est.flush();
  test::expect_one_restart_for_the_outage(est.health(), feed);
}

// A scan stamped 5 s ahead while the IMU runs is a stray: it is held (an outage would keep scans
// that far ahead, lidar.outage_track_max_s), rejected when the next scan does not follow it,
// and the stream goes on. Accepted, it would have blocked the real scans for 5 s.
TEST(EstimatorInput, AStrayScanFarAheadOfARunningImuIsRejected) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 6.0;
  SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(EstimatorConfig::load_file("configs/lio.yaml"), simulator.calib());
  struct StrayScan : test::Harness {
    using Harness::Harness;
    Estimator* est = nullptr;
    std::optional<MessageStatus> stray;
    void on_lidar(const LidarScan& s) override {
      if (!stray && s.t_ns >= s_to_ns(4.0)) {
        LidarScan ahead = s;
        ahead.t_ns += s_to_ns(5.0);
        stray = est->add_lidar_scan(ahead);
      }
      Harness::on_lidar(s);
    }
  } feed(est, simulator.calib());
  feed.est = &est;
  simulator.run(feed);
  est.flush();
  const Health& h = est.health();
  ASSERT_TRUE(feed.stray.has_value());
  EXPECT_EQ(*feed.stray, MessageStatus::kAccepted);  // held
  EXPECT_EQ(h.lidar.rejected_invalid, 1u);
  EXPECT_NE(h.lidar.last_error.find("the next scan did not follow it"), std::string::npos)
      << h.lidar.last_error;
  EXPECT_EQ(h.lidar.rejected_order, 0u);
  EXPECT_EQ(h.reinitializations, 0u) << h.last_event;
  EXPECT_EQ(h.lidar.received, accounted(h.lidar));
  EXPECT_GE(feed.results.size(), 50u);  // 10 Hz from the first state at 0.5 s
}

// A real outage (the stream goes on after the gap): reported once, one restart at its end,
// not one per tick of the state clock inside it.
TEST(EstimatorInput, AnImuOutageRestartsOnceAtItsEnd) {
  Estimator est(imu_only_config(), simulated_calib());
  const TimeNs t0 = 1'000'000'000;
  int genuine = feed_rest(est, t0, t0 + s_to_ns(3.0));
  genuine += feed_rest(est, t0 + s_to_ns(33.0), t0 + s_to_ns(36.0));
  est.flush();
  const Health& h = est.health();
  EXPECT_EQ(h.imu.used, static_cast<std::uint64_t>(genuine));
  EXPECT_EQ(h.imu.received, accounted(h.imu));
  EXPECT_EQ(h.imu_gaps, 1u);
  EXPECT_EQ(h.reinitializations, 1u) << h.last_event;
  const std::optional<StateEstimate> s = est.latest_state();
  ASSERT_TRUE(s.has_value());
  EXPECT_GT(s->state.t_ns, t0 + s_to_ns(35.9));
  EXPECT_LT(s->state.v_w.norm(), 0.05);  // held in place and at rest over the outage
}

// An aiding message older than the newest state would be fused on the next one, away from
// where it was measured; a message stamped far ahead of the IMU (the estimator's clock) would
// block its stream. Both are rejected with their reasons, and the next good one is taken.
TEST(EstimatorInput, LateAndFarAheadAidingMessagesAreRejected) {
  const DatasetCalib calib = simulated_calib();
  ASSERT_TRUE(calib.mag.has_value());
  const TimeNs t0 = 1'000'000'000;
  const std::unique_ptr<Estimator> estimator = liomo_without_lidar_at_rest(calib, t0);
  Estimator& est = *estimator;
  const TimeNs newest_imu = t0 + s_to_ns(3.0) - kImuPeriodNs;
  const TimeNs offset = s_to_ns(calib.mag->base.time_offset_s);
  const MagSample late{t0 + s_to_ns(1.5) - offset, {20.0, 0.0, -40.0}};
  EXPECT_EQ(est.add_magnetometer(late), MessageStatus::kRejectedLate);
  EXPECT_NE(est.health().mag.last_error.find("older than the newest state"), std::string::npos)
      << est.health().mag.last_error;
  const MagSample ahead{newest_imu + s_to_ns(5.0) - offset, {20.0, 0.0, -40.0}};
  EXPECT_EQ(est.add_magnetometer(ahead), MessageStatus::kRejectedInvalid);
  EXPECT_NE(est.health().mag.last_error.find("ahead of the newest IMU sample"), std::string::npos)
      << est.health().mag.last_error;
  const MagSample good{newest_imu - offset, {20.0, 0.0, -40.0}};
  EXPECT_EQ(est.add_magnetometer(good), MessageStatus::kAccepted);
  EXPECT_EQ(est.health().mag.rejected_late, 1u);
  EXPECT_EQ(est.health().mag.rejected_invalid, 1u);
}

// The flow calibration's kind picks which of its noises replaces the preset's: a reading of
// the other kind used to be fused with that noise. It is rejected with the reason.
TEST(EstimatorInput, AFlowReadingOfTheOtherKindIsRejected) {
  const DatasetCalib calib = simulated_calib();
  ASSERT_TRUE(calib.flow.has_value());
  const TimeNs t0 = 1'000'000'000;
  const std::unique_ptr<Estimator> estimator = liomo_without_lidar_at_rest(calib, t0);
  Estimator& est = *estimator;
  FlowSample f;
  f.t_ns = t0 + s_to_ns(2.99) - s_to_ns(calib.flow->base.time_offset_s);
  f.angular = !calib.flow->angular;
  f.height_m = 1.0;
  f.quality = 200;
  EXPECT_EQ(est.add_optical_flow(f), MessageStatus::kRejectedInvalid);
  EXPECT_NE(est.health().flow.last_error.find("but the flow0 calibration is"), std::string::npos)
      << est.health().flow.last_error;
  f.angular = calib.flow->angular;
  EXPECT_EQ(est.add_optical_flow(f), MessageStatus::kAccepted);
}

// A magnetometer whose first reading comes after the static window gives no initial heading:
// the world's yaw is then the first pose's, and heading factors would pull it by an arbitrary
// offset. Its readings are counted as ignored, with the reason, instead of being fused.
TEST(EstimatorInput, AMagnetometerWithoutAnInitialHeadingSitsTheRunOut) {
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/liomo.yaml");
  cfg.use_lidar = cfg.use_flow = cfg.use_range = false;
  const DatasetCalib calib = simulated_calib();
  Estimator est(cfg, calib);
  const TimeNs t0 = 1'000'000'000;
  feed_rest(est, t0, t0 + s_to_ns(2.0));  // initialized at t0 + 1 s, no magnetometer yet
  ASSERT_TRUE(est.initialized());
  const TimeNs offset = s_to_ns(calib.mag->base.time_offset_s);
  for (TimeNs t = t0 + s_to_ns(2.0); t < t0 + s_to_ns(4.0); t += 20'000'000) {
    feed_rest(est, t, t + 20'000'000);
    ASSERT_EQ(est.add_magnetometer({t - offset, {20.0, 0.0, -40.0}}), MessageStatus::kAccepted);
  }
  est.flush();
  const SensorHealth& m = est.health().mag;
  EXPECT_EQ(m.used, 0u);
  EXPECT_GT(m.ignored, 5u);
  EXPECT_EQ(m.received, accounted(m));
  EXPECT_NE(m.last_error.find("no initial heading"), std::string::npos) << m.last_error;
}

// A scan of missed returns only (non-finite, or every point at the origin) holds no return.
TEST(EstimatorInput, AScanWithoutAFiniteReturnIsInvalid) {
  Estimator est(test::lio_config(), simulated_calib());
  const TimeNs t0 = 1'000'000'000;
  feed_rest(est, t0, t0 + s_to_ns(1.0));
  LidarScan scan;
  scan.t_ns = t0 + s_to_ns(0.5);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scan.points.assign(100, LidarPoint{nan, nan, nan, 0.0f, 0, 0.0f});
  EXPECT_EQ(est.add_lidar_scan(scan), MessageStatus::kRejectedInvalid);
  EXPECT_NE(est.health().lidar.last_error.find("without a finite return"), std::string::npos)
      << est.health().lidar.last_error;
  scan.t_ns += s_to_ns(0.1);
  scan.points.assign(100, LidarPoint{});
  EXPECT_EQ(est.add_lidar_scan(scan), MessageStatus::kRejectedInvalid);
  scan.points.back() = LidarPoint{3.0f, 1.0f, 0.5f, 0.0f, 0, 0.0f};
  EXPECT_EQ(est.add_lidar_scan(scan), MessageStatus::kAccepted);
  EXPECT_EQ(est.health().lidar.rejected_invalid, 2u);
}

}  // namespace
}  // namespace lpvimo

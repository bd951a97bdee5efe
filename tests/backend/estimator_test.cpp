#include "lpvimo/estimator.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

#include "estimator_harness.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/io/dataset.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "lpvimo/sim/scenes.hpp"

namespace lpvimo {
namespace {

using test::accounted;
using test::Harness;
using test::lio_config;
using ::testing::HasSubstr;

TEST(Estimator, LidarInertialOdometryOnShortSimulatedSequence) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 10.0;  // 3 s static start, then motion
  sim.camera = sim.mag = sim.flow = false;
  const SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(lio_config(), simulator.calib());
  Harness h(est, simulator.calib());
  simulator.run(h);
  est.flush();

  ASSERT_TRUE(est.initialized()) << est.health().init_report;
  ASSERT_GT(h.results.size(), 60u);
  EXPECT_EQ(est.health().reinitializations, 0u) << est.health().last_event;
  EXPECT_GE(est.health().lidar_frontend.registrations_ok, h.results.size() - 1);
  const double rmse = h.first_pose_aligned_rmse();
  std::printf("LIO on 10 s of scene a: %zu scans, first-pose aligned ATE RMSE %.4f m\n",
              h.results.size(), rmse);
  EXPECT_LT(rmse, 0.05);

  // IMU-rate output: a state at the newest IMU stamp with a positive definite covariance.
  const auto latest = est.latest_state();
  ASSERT_TRUE(latest.has_value());
  EXPECT_TRUE(latest->state.is_valid());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 15, 15>> es(latest->covariance);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  EXPECT_FALSE(est.keyframes().empty());
  EXPECT_FALSE(est.map_points().empty());

  // The global pose graph without height readings: the window's own values, one per state.
  const SmoothedTrajectory smoothed = est.smoothed_trajectory();
  ASSERT_EQ(smoothed.poses.size(), h.results.size());
  EXPECT_EQ(smoothed.report.height_factors, 0u);
  EXPECT_EQ(smoothed.report.relative_factors, h.results.size() - 1);
  EXPECT_LT(
      (smoothed.poses.back().T_w_b.translation() - h.results.back().T_w_b.translation()).norm(),
      0.01);
  EstimatorConfig without = lio_config();
  without.pose_graph.enabled = false;
  EXPECT_THROW(Estimator(without, simulator.calib()).smoothed_trajectory(), ConfigError);
}

// With reinitializations the smoothed trajectory used to miss the window's states of each
// restart (reported online, never nodes) and hold each restart's own state (never reported):
// now it has exactly the reported stamps.
TEST(Estimator, TheSmoothedTrajectoryHasOnePosePerReportedStateAcrossReinitializations) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 8.0;
  sim.camera = sim.mag = sim.flow = false;
  const SceneSimulator simulator(make_scene('a'), sim);
  EstimatorConfig cfg = lio_config();
  cfg.divergence.max_speed_mps = 0.6;  // the cart drives faster: a restart at every state
  Estimator est(cfg, simulator.calib());
  Harness h(est, simulator.calib());
  simulator.run(h);
  est.flush();
  ASSERT_GT(est.health().reinitializations, 3u);
  std::vector<TimeNs> reported, smoothed;
  for (const StateUpdate& r : h.results) reported.push_back(r.t_ns);
  for (const auto& n : est.smoothed_trajectory().poses) smoothed.push_back(n.t_ns);
  EXPECT_EQ(smoothed, reported);
}

// LIOMO: the magnetometer makes the world frame ENU, so the estimate must agree with the
// simulator's (ENU) ground truth in yaw without any yaw alignment; flow and height factors are
// fused and every gate is exercised.
TEST(Estimator, LiomoFusesMagnetometerFlowAndHeight) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 10.0;
  sim.camera = false;
  const SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(EstimatorConfig::load_file("configs/liomo.yaml"), simulator.calib());
  Harness h(est, simulator.calib());
  simulator.run(h);
  est.flush();
  ASSERT_TRUE(est.initialized()) << est.health().init_report;
  const Health& health = est.health();
  EXPECT_EQ(health.reinitializations, 0u) << health.last_event;
  EXPECT_GT(health.mag_gates.accepted, 50u);
  EXPECT_GT(health.flow.used, 200u);
  EXPECT_GT(health.ground.fused, 200u);
  // Every message ends in exactly one counter of its sensor.
  const SensorHealth& m = health.mag;
  EXPECT_EQ(m.received, accounted(m))
      << "used " << m.used << " superseded " << m.superseded << " skipped " << m.skipped
      << " order " << m.rejected_order << " " << m.last_error;
  EXPECT_EQ(m.gated, health.mag_gates.evaluated - health.mag_gates.accepted);
  const SensorHealth& f = health.flow;
  EXPECT_EQ(f.received, accounted(f)) << "used " << f.used << " gated " << f.gated << " skipped "
                                      << f.skipped << " " << f.last_error;
  EXPECT_EQ(f.gated, health.flow_gates.evaluated - health.flow_gates.accepted);
  // The heights here are the flow module's: counted with their flow message, not as range ones.
  EXPECT_EQ(health.range.received, 0u);
  EXPECT_EQ(accounted(health.range), 0u);
  // The per-state decisions add up to the gate counters, and only accepted readings are fused.
  std::size_t decisions = 0, accepted = 0;
  for (const StateUpdate& u : h.results) {
    if (!u.magnetometer) continue;
    ++decisions;
    accepted += u.magnetometer->result.accepted();
    EXPECT_LE(std::llabs(u.magnetometer->t_ns - u.t_ns), 50'000'000);  // nearest reading
  }
  EXPECT_EQ(decisions, health.mag_gates.evaluated);
  EXPECT_EQ(accepted, health.mag_gates.accepted);
  EXPECT_EQ(accepted, m.used);
  // Yaw of the last estimate against the truth at the same stamp (no alignment).
  const StateUpdate& last = h.results.back();
  const NavState* truth = &h.truth.front();
  for (const auto& s : h.truth) {
    if (std::llabs(s.t_ns - last.t_ns) < std::llabs(truth->t_ns - last.t_ns)) truth = &s;
  }
  const double yaw_error = wrap_angle(yaw_of(last.T_w_b.rotation()) - yaw_of(truth->R_w_b()));
  std::printf(
      "LIOMO on 10 s of scene a: ATE %.4f m, final ENU yaw error %.3f deg, mag accepted "
      "%zu of %zu\n",
      h.first_pose_aligned_rmse(), yaw_error * 180.0 / M_PI, health.mag_gates.accepted,
      health.mag_gates.evaluated);
  EXPECT_LT(std::abs(yaw_error), 2.0 * M_PI / 180.0);
  EXPECT_LT(h.first_pose_aligned_rmse(), 0.05);

  // The global pose graph (on in liomo.yaml): one smoothed pose per reported state, every
  // fused height reading on a node, and close to the online estimate over 10 s.
  const SmoothedTrajectory smoothed = est.smoothed_trajectory();
  ASSERT_EQ(smoothed.poses.size(), h.results.size());
  EXPECT_EQ(smoothed.report.unmatched_heights, 0u);
  EXPECT_EQ(smoothed.report.height_factors + smoothed.report.sloped_heights, health.ground.fused);
  EXPECT_GT(smoothed.report.height_factors, 200u);
  EXPECT_EQ(smoothed.report.relative_factors, smoothed.poses.size() - 1);
  double max_diff = 0.0;
  for (std::size_t i = 0; i < h.results.size(); ++i) {
    EXPECT_EQ(smoothed.poses[i].t_ns, h.results[i].t_ns);
    max_diff =
        std::max(max_diff,
                 (smoothed.poses[i].T_w_b.translation() - h.results[i].T_w_b.translation()).norm());
  }
  const double online_rmse = h.first_pose_aligned_rmse();
  for (std::size_t i = 0; i < h.results.size(); ++i) h.results[i].T_w_b = smoothed.poses[i].T_w_b;
  std::printf("smoothed: ATE %.4f m, max %.4f m from the online estimate, %d iterations\n",
              h.first_pose_aligned_rmse(), max_diff, smoothed.report.iterations);
  EXPECT_LT(max_diff, 0.05);
  EXPECT_LT(h.first_pose_aligned_rmse(), std::max(0.01, 2.0 * online_rmse));
}

// A flow sensor that drops frames: every fourth reading is not delivered and the next one
// carries half of the missed frame's motion (β = 0.5 in flow_dropped_frames.hpp). With the
// sensor's frame period configured, the estimator rescales each reading after a gap and
// counts it.
class DroppingFlowFrames final : public Harness {
 public:
  using Harness::Harness;
  void on_flow(const FlowSample& f) override {
    if (++count_ % 4 == 0) {
      carry_ = true;
      return;
    }
    FlowSample out = f;
    if (carry_) {
      out.v_x_mps *= 1.5;
      out.v_y_mps *= 1.5;
      ++after_gap;
    }
    carry_ = false;
    Harness::on_flow(out);
  }
  std::size_t after_gap = 0;

 private:
  std::size_t count_ = 0;
  bool carry_ = false;
};

TEST(Estimator, FlowReadingsAfterDroppedFramesAreRescaled) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 10.0;
  sim.camera = false;
  const SceneSimulator simulator(make_scene('a'), sim);
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/liomo.yaml");
  cfg.flow.frame_period_s = 1.0 / sim.flow_config.rate_hz;
  Estimator est(cfg, simulator.calib());
  DroppingFlowFrames h(est, simulator.calib());
  simulator.run(h);
  est.flush();
  const Health& health = est.health();
  ASSERT_TRUE(est.initialized()) << health.init_report;
  EXPECT_EQ(health.reinitializations, 0u) << health.last_event;
  // Every fused or gated reading after a gap is counted; readings before initialisation and
  // the simulator's own dropouts (gaps too) make the two differ a little.
  const double counted = static_cast<double>(health.flow_after_dropped_frames);
  std::printf("flow readings after a gap: %zu made, %.0f rescaled\n", h.after_gap, counted);
  EXPECT_GT(counted, 0.7 * h.after_gap);
  EXPECT_LT(counted, 1.3 * h.after_gap);
  EXPECT_LT(h.first_pose_aligned_rmse(), 0.05);
}

// An IMU outage in mid-run: the estimator reports it, restarts from the last good state and
// keeps tracking instead of diverging or stalling.
class GapHarness final : public DatasetConsumer {
 public:
  GapHarness(Estimator& est, TimeNs gap_begin, TimeNs gap_end)
      : est_(est), begin_(gap_begin), end_(gap_end) {
    est_.set_update_callback([this](const StateUpdate& u) { updates.push_back(u); });
  }
  void on_imu(const ImuSample& s) override {
    if (s.t_ns < begin_ || s.t_ns > end_) est_.add_imu(s);
  }
  void on_lidar(const LidarScan& s) override { est_.add_lidar_scan(s); }
  std::vector<StateUpdate> updates;

 private:
  Estimator& est_;
  TimeNs begin_, end_;
};

// initial_prior.gyro_bias_from_window: the first state's bias prior is the window's mean rate
// fused with the a-priori spread, reported in init_report.
TEST(Estimator, GyroBiasPriorFromTheStaticWindow) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 4.0;  // static until 3 s
  sim.camera = sim.mag = sim.flow = false;
  const SceneSimulator simulator(make_scene('a'), sim);
  EstimatorConfig cfg = lio_config();
  cfg.initial_prior.gyro_bias_from_window = true;
  Estimator est(cfg, simulator.calib());
  Harness h(est, simulator.calib());
  simulator.run(h);
  est.flush();
  ASSERT_TRUE(est.initialized()) << est.health().init_report;
  const std::string& report = est.health().init_report;
  EXPECT_NE(report.find("gyro bias prior from the window"), std::string::npos) << report;
  ASSERT_FALSE(h.results.empty());
  // The estimator initializes on the first 0.5 s of rest: 1.7e-4 rad/s/√Hz white noise gives
  // σ ≈ 2.5e-4 rad/s per axis with the Earth-rate term.
  const Eigen::Vector3d error = h.results.front().state.b_g - sim.imu_config.initial_gyro_bias;
  std::printf("first state's gyro bias error (%.2e, %.2e, %.2e) rad/s\n%s", error.x(), error.y(),
              error.z(), report.c_str());
  EXPECT_LT(error.cwiseAbs().maxCoeff(), 8e-4);
  EXPECT_EQ(est.health().reinitializations, 0u) << est.health().last_event;
}

// At rest |f| = g, so the accelerometer bias along gravity is observable from the static
// window; without it an IMU with nothing else in the window (no LiDAR, no camera) takes the
// difference as a vertical acceleration.
TEST(Estimator, AccBiasPriorAlongGravityFromTheStaticWindow) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 3.0;  // static until 3 s
  sim.lidar = sim.camera = sim.mag = sim.flow = false;
  const SceneSimulator simulator(make_scene('a'), sim);
  auto run = [&](bool from_window) {
    EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
    cfg.use_camera = false;
    cfg.initial_prior.acc_bias_from_window = from_window;
    Estimator est(cfg, simulator.calib());
    Harness h(est, simulator.calib());
    simulator.run(h);
    est.flush();
    EXPECT_TRUE(est.initialized()) << est.health().init_report;
    return h.results;
  };
  const auto with = run(true);
  const auto without = run(false);
  ASSERT_GT(with.size(), 5u);
  ASSERT_GT(without.size(), 5u);
  const NavState& first = with.front().state;
  const Eigen::Vector3d up_b = first.R_w_b().transpose() * Eigen::Vector3d::UnitZ();
  const double true_up_bias = sim.imu_config.initial_acc_bias.dot(up_b);
  std::printf("bias along up: %.4f (true %.4f) m/s^2; speed at %.1f s: %.4f with, %.4f without\n",
              first.b_a.dot(up_b), true_up_bias, ns_to_s(with.back().t_ns),
              with.back().state.v_w.norm(), without.back().state.v_w.norm());
  EXPECT_NEAR(first.b_a.dot(up_b), true_up_bias, 0.01);  // white noise over the window
  EXPECT_LT(first.b_a.cross(up_b).norm(), 1e-12);        // nothing horizontal is guessed
  EXPECT_LT(with.back().state.v_w.norm(), 0.03);         // the rest stays at rest
  EXPECT_GT(without.back().state.v_w.norm(),             // the bias read as a climb
            3.0 * with.back().state.v_w.norm());
}

TEST(Estimator, RecoversFromAnImuOutage) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 9.0;
  sim.camera = sim.mag = sim.flow = false;
  const SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(lio_config(), simulator.calib());
  const TimeNs t0 = simulator.path().t_begin_ns();
  GapHarness h(est, t0 + s_to_ns(5.0), t0 + s_to_ns(5.4));
  simulator.run(h);
  est.flush();
  const Health& health = est.health();
  EXPECT_GE(health.imu_gaps, 1u);
  EXPECT_GE(health.reinitializations, 1u);
  EXPECT_NE(health.last_event.find("reinitialized"), std::string::npos) << health.last_event;
  // The scans of the restarts are counted too (skipped), not lost.
  EXPECT_EQ(health.lidar.received, accounted(health.lidar)) << health.lidar.last_error;
  ASSERT_FALSE(h.updates.empty());
  // Still producing states after the outage, up to the end of the data, with a sane speed.
  EXPECT_GT(h.updates.back().t_ns, t0 + s_to_ns(8.5));
  EXPECT_LT(h.updates.back().state.v_w.norm(), 5.0);
  EXPECT_EQ(health.estimator, SubsystemStatus::kOk);
  // The pose graph keeps every reported state (those of the window at the restart as the last
  // good solve left them) and restarts its chain after them.
  const SmoothedTrajectory smoothed = est.smoothed_trajectory();
  EXPECT_EQ(smoothed.poses.size(), h.updates.size());
  EXPECT_LT(smoothed.report.relative_factors + 1, smoothed.poses.size());  // a break
  EXPECT_GE(smoothed.report.relative_factors + 1 + health.reinitializations,
            smoothed.poses.size());  // at most one per reinitialization
  EXPECT_TRUE(smoothed.report.converged);
}

TEST(Estimator, RejectsInvalidInputWithReasonsAndCounts) {
  SimulationConfig sim = SimulationConfig::defaults();
  const SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(lio_config(), simulator.calib());
  ImuSample s;
  s.t_ns = 1'000'000'000;
  s.acc_mps2 = {0, 0, 9.81};
  EXPECT_EQ(est.add_imu(s), MessageStatus::kAccepted);
  EXPECT_EQ(est.add_imu(s), MessageStatus::kRejectedOrder);  // duplicate
  s.t_ns -= 1000;
  EXPECT_EQ(est.add_imu(s), MessageStatus::kRejectedOrder);  // going back
  s.t_ns += 10'000'000;
  s.gyro_radps.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(est.add_imu(s), MessageStatus::kRejectedInvalid);
  EXPECT_EQ(est.health().imu.received, 4u);
  EXPECT_EQ(est.health().imu.used, 1u);
  EXPECT_EQ(est.health().imu.rejected_order, 2u);
  EXPECT_EQ(est.health().imu.rejected_invalid, 1u);
  EXPECT_NE(est.health().imu.last_error.find("non-finite"), std::string::npos);

  LidarScan empty;
  empty.t_ns = 2'000'000'000;
  EXPECT_EQ(est.add_lidar_scan(empty), MessageStatus::kRejectedInvalid);
  EXPECT_EQ(est.health().lidar.rejected_invalid, 1u);
  EXPECT_FALSE(est.latest_state().has_value());  // not initialized yet
}

// A stream's first stamp has no lower bound: 0 ns (or a negative stamp after a time offset) is a
// valid first message, not a "duplicate" of a default; only the repeat is one.
TEST(Estimator, AnAidingStreamsFirstMessageAtStampZeroIsAccepted) {
  SimulationConfig sim = SimulationConfig::defaults();
  const SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(EstimatorConfig::load_file("configs/liomo.yaml"), simulator.calib());
  ASSERT_TRUE(simulator.calib().mag && simulator.calib().flow);
  MagSample mag;
  mag.t_ns = -s_to_ns(simulator.calib().mag->base.time_offset_s);  // exactly 0 ns on the IMU clock
  mag.field_uT = {20.0, 0.0, -40.0};
  EXPECT_EQ(est.add_magnetometer(mag), MessageStatus::kAccepted) << est.health().mag.last_error;
  EXPECT_EQ(est.add_magnetometer(mag), MessageStatus::kRejectedOrder);
  EXPECT_NE(est.health().mag.last_error.find("duplicate"), std::string::npos);
  FlowSample flow;  // a first stamp before 0 on the IMU clock
  flow.t_ns = -s_to_ns(1.0) - s_to_ns(simulator.calib().flow->base.time_offset_s);
  flow.height_m = 0.3;
  EXPECT_EQ(est.add_optical_flow(flow), MessageStatus::kAccepted) << est.health().flow.last_error;
  flow.t_ns -= 1;
  EXPECT_EQ(est.add_optical_flow(flow), MessageStatus::kRejectedOrder);
  EXPECT_NE(est.health().flow.last_error.find("going back"), std::string::npos);
  EXPECT_EQ(est.health().mag.rejected_order, 1u);
  EXPECT_EQ(est.health().flow.rejected_order, 1u);
}

// The first `duration_s` of a scene with the IMU and the flow module in its raw form: angular
// flow (50 Hz) and a separate range sensor (range0); no LiDAR, camera or magnetometer.
SimulationConfig cart_with_raw_flow_and_range(double duration_s) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = duration_s;
  sim.camera = false;
  sim.lidar = false;
  sim.mag = false;
  sim.flow_config.angular = true;
  return sim;
}

// IMU + range alone on the simulated cart, whose body starts ≈ 0.9 m above its floor: the first
// reading anchors the ground (the world origin is the first pose, not a point on the floor), so
// the height factors hold the true height. With the ground taken at z = 0 they pulled the state
// up by the body's height (z +2.4 m after 3 s).
TEST(Estimator, RangeHoldsTheHeightOfAVehicleThatStartsAboveItsGround) {
  const SceneSimulator simulator(make_scene('a'), cart_with_raw_flow_and_range(8.0));
  ASSERT_TRUE(simulator.calib().range);
  const EstimatorConfig config = EstimatorConfig::load(ConfigReader::from_string(
      "use_lidar: false\nstate_rate_hz: 20.0\nuse_flow: false\nuse_range: true\n", "imu_range"));
  Estimator est(config, simulator.calib());
  Harness h(est, simulator.calib());
  simulator.run(h);
  est.flush();
  ASSERT_TRUE(est.initialized()) << est.health().init_report;
  ASSERT_GT(h.results.size(), 100u);
  EXPECT_GT(est.health().range.used, 300u);
  EXPECT_EQ(est.health().ground.reanchors, 0u);  // flat floor: no change of level
  const double z0_true = h.truth_at(h.results.front().t_ns).p_w_b.z();
  double max_z_error = 0.0;
  for (const auto& r : h.results) {
    const double dz = (r.T_w_b.translation().z() - h.results.front().T_w_b.translation().z()) -
                      (h.truth_at(r.t_ns).p_w_b.z() - z0_true);
    max_z_error = std::max(max_z_error, std::abs(dz));
  }
  EXPECT_LT(max_z_error, 0.05);
  // A LiDAR scan given to this configuration is valid but not fused: ignored, not invalid.
  LidarScan scan;
  scan.t_ns = h.results.back().t_ns;
  scan.points.push_back({5.0f, 0.0f, 0.0f, 0.0f, 8, 0.0f});
  EXPECT_EQ(est.add_lidar_scan(scan), MessageStatus::kIgnored);
  EXPECT_EQ(est.health().lidar.ignored, 1u);
  EXPECT_EQ(est.health().lidar.rejected_invalid, 0u);
}

// Raw angular flow needs a range: its distance is the range reading, or with
// distance_from_state the state's height above the range's ground level (not the first pose's).
TEST(Estimator, RawAngularFlowWithoutARangeIsAConfigError) {
  const SceneSimulator simulator(make_scene('a'), cart_with_raw_flow_and_range(1.0));
  for (const char* from_state : {"false", "true"}) {
    EXPECT_THROW(Estimator(EstimatorConfig::load(ConfigReader::from_string(
                               std::string("use_lidar: false\nuse_flow: true\nuse_range: false\n"
                                           "optical_flow:\n  distance_from_state: ") +
                                   from_state + "\n",
                               "flow_no_range")),
                           simulator.calib()),
                 ConfigError)
        << from_state;
  }
}

// A flow frame period written for another sensor (the PMW3901's 9.9 ms against a 50 Hz module)
// is found out from the reading gaps and reported, and the dropped-frame rescaling stops; the
// sensor's own period passes.
TEST(Estimator, FlowFramePeriodThatDoesNotFitTheReadingsIsReported) {
  const SceneSimulator simulator(make_scene('a'), cart_with_raw_flow_and_range(4.0));
  for (const double period_s : {0.0099, 0.02}) {
    const EstimatorConfig config = EstimatorConfig::load(ConfigReader::from_string(
        "use_lidar: false\nuse_flow: true\nuse_range: true\noptical_flow:\n  frame_period_s: " +
            std::to_string(period_s) + "\n",
        "flow_period"));
    Estimator est(config, simulator.calib());
    Harness h(est, simulator.calib());
    simulator.run(h);
    est.flush();
    const Health& health = est.health();
    ASSERT_GT(health.flow.used, 100u);
    if (period_s < 0.01) {
      EXPECT_TRUE(health.flow_frame_period_mismatch);
      EXPECT_LE(health.flow_after_dropped_frames, 50u);  // only before the verdict
      EXPECT_EQ(health.flow.status, SubsystemStatus::kDegraded);
    } else {
      EXPECT_FALSE(health.flow_frame_period_mismatch);
      EXPECT_EQ(health.flow_after_dropped_frames, 0u);
    }
  }
}

// The flow σ comes from flow0's calibration where it states one (the simulated module's
// 0.02 m/s per metre of height), not from the config; noise_from_calibration: false keeps the
// config's. The config here states a σ 50× too large and the IMU is a noisy one (30× the
// default densities, stated so in its calibration), so the velocity rests on the flow: weighted
// by its own noise it is held closer to the truth.
TEST(Estimator, FlowNoiseStatedByTheCalibrationIsUsed) {
  SimulationConfig sim = cart_with_raw_flow_and_range(6.0);
  sim.flow_config.angular = false;  // the module's velocity and height
  sim.imu_config.noise = sim.imu_config.noise.scaled(30.0);
  const SceneSimulator simulator(make_scene('a'), sim);
  ASSERT_DOUBLE_EQ(simulator.calib().flow->velocity_noise_mps, 0.02);
  double rms_velocity_error[2] = {0, 0};
  for (const bool from_calibration : {true, false}) {
    const EstimatorConfig config = EstimatorConfig::load(ConfigReader::from_string(
        std::string("use_lidar: false\nuse_flow: true\nuse_range: true\n"
                    "optical_flow:\n  velocity_noise_mps_per_m: 1.0\n  noise_from_calibration: ") +
            (from_calibration ? "true" : "false") + "\n",
        "flow_noise"));
    Estimator est(config, simulator.calib());
    Harness h(est, simulator.calib());
    simulator.run(h);
    est.flush();
    EXPECT_EQ(est.health().flow_noise_from_calibration, from_calibration);
    ASSERT_GT(est.health().flow.used, 200u);
    ASSERT_GT(h.results.size(), 50u);
    double sum = 0.0;
    for (const auto& r : h.results) {  // in the body frame: the world yaw is the first pose's
      const NavState& t = h.truth_at(r.t_ns);
      sum +=
          (r.state.R_w_b().transpose() * r.state.v_w - t.R_w_b().transpose() * t.v_w).squaredNorm();
    }
    rms_velocity_error[from_calibration ? 0 : 1] = std::sqrt(sum / h.results.size());
  }
  EXPECT_LT(rms_velocity_error[0], 0.7 * rms_velocity_error[1])
      << rms_velocity_error[0] << " vs " << rms_velocity_error[1];
}

TEST(Estimator, ReportsANonStaticStartInsteadOfInitializing) {
  SimulationConfig sim = SimulationConfig::defaults();
  const SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(lio_config(), simulator.calib());
  // A vigorously rotating IMU with a LiDAR scan at the end of each 0.1 s.
  for (int i = 0; i <= 400; ++i) {
    ImuSample s;
    s.t_ns = 1'000'000'000LL + i * 5'000'000LL;
    s.acc_mps2 = {std::sin(0.1 * i), 0.5, 9.81};
    s.gyro_radps = {0.0, 0.0, 2.0 * std::sin(0.05 * i)};
    est.add_imu(s);
    if (i % 20 == 0 && i > 0) {
      LidarScan scan;
      scan.t_ns = s.t_ns - 100'000'000LL;
      scan.has_time = false;
      scan.points.push_back({5.0f, 0.0f, 0.0f, 0.0f, 8, 0.0f});
      est.add_lidar_scan(scan);
    }
  }
  est.flush();
  EXPECT_FALSE(est.initialized());
  EXPECT_EQ(est.health().estimator, SubsystemStatus::kFailed);
  EXPECT_NE(est.health().init_report.find("FAIL"), std::string::npos) << est.health().init_report;
  EXPECT_GT(est.health().lidar.skipped, 0u);
}

TEST(EstimatorConfig, LoadsPresetAndRejectsUnknownKeys) {
  const EstimatorConfig c = lio_config();
  EXPECT_EQ(c.window.size, 10);
  EXPECT_TRUE(c.use_lidar);
  EXPECT_THROW(EstimatorConfig::load(ConfigReader::from_string("windw:\n  size: 3\n", "typo.yaml")),
               ConfigError);
  EXPECT_THROW(
      EstimatorConfig::load(ConfigReader::from_string("window:\n  size: 1\n", "small.yaml")),
      ConfigError);
}

TEST(EstimatorConfig, GravityIsSetOnceAndTheStaticWindowMustBeUsable) {
  // static_init.gravity_mps2 used to be read and then overwritten by imu.gravity_mps2.
  try {
    EstimatorConfig::load(
        ConfigReader::from_string("static_init:\n  gravity_mps2: 9.7\n", "g.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'static_init.gravity_mps2'"));
  }
  // A static window shorter than the static check's minimum never initializes.
  try {
    EstimatorConfig::load(ConfigReader::from_string("static_window_s: 0.3\n", "w.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("w.yaml: key 'static_window_s' must be ≥ static_init"));
  }
  EXPECT_NO_THROW(EstimatorConfig::load(ConfigReader::from_string(
      "static_window_s: 0.3\nallow_moving_start: true\n", "moving.yaml")));
}

// Values far beyond any use crashed or hung the runs they were given to (found by mutating the
// presets' keys): a min_distance_px of 1e10 segfaulted the detection, klt_window_px 2^31-1
// threw std::bad_array_new_length, half_window 2^31-1 overflowed its own range check, a
// state_rate_hz of 1e6 or a static_window_s of 1e308 ran for hours, a noise scale of 1e308
// overflowed every IMU factor. Each is a ConfigError naming the key.
TEST(EstimatorConfig, ValuesFarBeyondAnyUseAreConfigErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"camera.tracker.min_distance_px=1e10", "'camera.tracker.min_distance_px'"},
      {"camera.tracker.klt_window_px=2147483647", "'camera.tracker.klt_window_px'"},
      {"camera.tracker.klt_pyramid_levels=2147483647", "'camera.tracker.klt_pyramid_levels'"},
      {"lidar.features.half_window=2147483647", "'lidar.features.half_window'"},
      {"lidar.features.sectors=100000000", "'lidar.features.sectors'"},
      {"state_rate_hz=1e6", "'state_rate_hz'"},
      {"static_window_s=1e308", "'static_window_s'"},
      {"imu_noise_scale=1e308", "'imu_noise_scale'"},
      {"lidar.outage_search_radius_m=1e4", "'lidar.outage_search_radius_m'"},
      {"lidar.outage_search_radius_m=0", "'lidar.outage_search_radius_m'"},
      {"lidar.outage_track_max_s=-1", "'lidar.outage_track_max_s'"},
      {"lidar.outage_track_max_s=21", "'lidar.outage_track_max_s'"},
  };
  for (const auto& [assignment, named] : cases) {
    try {
      EstimatorConfig::load_file("configs/lpvimo.yaml", {assignment});
      ADD_FAILURE() << assignment << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(named)) << assignment;
    }
  }
}

TEST(EstimatorConfig, AConfigBuiltInCodeIsCheckedByTheConstructor) {
  // window.size = 0 used to throw "newest_covariance: empty window" from inside add_lidar_scan.
  EstimatorConfig c = lio_config();
  c.window.size = 0;
  try {
    Estimator est(c, DatasetCalib{});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("EstimatorConfig: key 'window.size' must be ≥ 2"));
  }
  c = lio_config();
  c.state_rate_hz = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
  EXPECT_NO_THROW(lio_config().validate());
}

TEST(Estimator, LidarEnabledWithoutLidarCalibrationIsAConfigError) {
  EXPECT_THROW(Estimator(lio_config(), DatasetCalib{}), ConfigError);
}

}  // namespace
}  // namespace lpvimo

// IMU + flow + ToF fusion (configs/imu_flow.yaml) on the four real Crazyflie flights against the
// mocap: traj17 and traj18 (clean accelerometer), traj1 and traj13 (a 1–3 m/s² accelerometer
// offset in flight). The fusion must beat the naive dead-reckoning baseline of issue 8, must
// not diverge, and the accelerometer fault test must fire on the faulty flights only. Each run
// takes ~30 s of CPU.
#include <gtest/gtest.h>

#include <cstdio>

#include "crazyflie_run.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

struct Outcome {
  double ate_m, baseline_m;
  test::FlightRun run;
};

Outcome run(const std::string& root, const char* name) {
  const EstimatorConfig cfg = EstimatorConfig::load_file("configs/imu_flow.yaml");
  Outcome o{0.0, 0.0, test::run_flight(root, cfg)};
  o.ate_m = test::ate_origin_m(root, o.run.trajectory);
  o.baseline_m = test::ate_origin_m(
      root, test::dead_reckoning(root, cfg.range.offset_m, test::DeadReckoningDt::kGap));
  const AccFaultCounts& f = o.run.health.acc_fault;
  std::printf(
      "%s: ATE %.4f m, dead reckoning %.4f m, reinit %llu; accelerometer fault: %zu of %zu "
      "states, %zu onsets, max T %.1f\n",
      name, o.ate_m, o.baseline_m, static_cast<unsigned long long>(o.run.health.reinitializations),
      f.in_fault, f.tested, f.onsets, f.max_statistic);
  return o;
}

TEST(CrazyflieFusion, CleanFlightTraj17) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj17");
  const Outcome o = run(root, "traj17");
  EXPECT_EQ(o.run.health.reinitializations, 0u);
  EXPECT_LT(o.ate_m, o.baseline_m);
  EXPECT_LT(o.ate_m, 0.30);                      // measured 0.264 (docs/results.md)
  EXPECT_EQ(o.run.health.acc_fault.onsets, 0u);  // no false alarm on a clean accelerometer
}

// The second clean flight, where the flow reads 13 % short: the readings after dropped frames
// made the fault test fire twice here before they were rescaled (docs/results.md).
TEST(CrazyflieFusion, CleanFlightTraj18) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj18");
  const Outcome o = run(root, "traj18");
  EXPECT_EQ(o.run.health.reinitializations, 0u);
  EXPECT_LT(o.ate_m, o.baseline_m);
  EXPECT_LT(o.ate_m, 0.25);  // measured 0.184
  EXPECT_EQ(o.run.health.acc_fault.onsets, 0u);
  EXPECT_GT(o.run.health.flow_after_dropped_frames, 300u);  // 349 of the fused readings
}

// A faulty flight: survives without a reinitialization, beats the baseline, stays below
// `max_ate_m`, and the fault is declared within `max_onset_s` of the first state.
void expect_fault_survived(const Outcome& o, double max_ate_m, double max_onset_s) {
  EXPECT_EQ(o.run.health.reinitializations, 0u);
  EXPECT_LT(o.ate_m, o.baseline_m);
  EXPECT_LT(o.ate_m, max_ate_m);
  EXPECT_GE(o.run.health.acc_fault.onsets, 1u);
  ASSERT_GT(o.run.health.acc_fault.first_onset_ns, 0);
  EXPECT_LT(ns_to_s(o.run.health.acc_fault.first_onset_ns - o.run.states.front().t_ns),
            max_onset_s);
}

// 207 m before the fault test; the offset appears with the rotors, so the fault is declared
// during the take-off. Measured 0.249 m.
TEST(CrazyflieFusion, AccelerometerFaultTraj1) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj1");
  expect_fault_survived(run(root, "traj1"), 0.30, 2.0);
}

// 60 m before the fault test; the offset is already there on the ground (initial tilt ≈ 6°
// off). Measured 0.323 m.
TEST(CrazyflieFusion, AccelerometerFaultTraj13) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj13");
  expect_fault_survived(run(root, "traj13"), 0.38, 3.0);
}

}  // namespace
}  // namespace lpvimo

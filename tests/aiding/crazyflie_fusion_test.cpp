// IMU + flow + ToF fusion (configs/imu_flow.yaml) on two real Crazyflie flights against the
// mocap: traj17 (clean accelerometer) and traj1 (a 3 m/s² accelerometer offset in flight). The
// fusion must beat the naive dead-reckoning baseline of issue 8, must not diverge, and the
// accelerometer fault test must fire on traj1 only. Each run takes ~30 s of CPU.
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
  EXPECT_LT(o.ate_m, 0.30);                      // measured 0.263 (docs/results.md)
  EXPECT_EQ(o.run.health.acc_fault.onsets, 0u);  // no false alarm on a clean accelerometer
}

TEST(CrazyflieFusion, AccelerometerFaultTraj1) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj1");
  const Outcome o = run(root, "traj1");
  EXPECT_EQ(o.run.health.reinitializations, 0u);  // survives (207 m before the fault test)
  EXPECT_LT(o.ate_m, o.baseline_m);
  EXPECT_LT(o.ate_m, 0.37);  // measured 0.339
  EXPECT_GE(o.run.health.acc_fault.onsets, 1u);
  // Declared within the first 2 s of the run (the offset appears with the rotors).
  ASSERT_GT(o.run.health.acc_fault.first_onset_ns, 0);
  EXPECT_LT(ns_to_s(o.run.health.acc_fault.first_onset_ns - o.run.states.front().t_ns), 2.0);
}

}  // namespace
}  // namespace lpvimo

// IMU outages under a moving LiDAR platform: the scans inside the outage track the body, and
// the first scan after it places the restart state (docs/backend.md §"Message flow"). Scene a's
// cart starts from rest at 3.3 s, drives at 1 m/s and turns by 90° at about 20–22 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "estimator_harness.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "lpvimo/sim/scenes.hpp"

namespace lpvimo {
namespace {

// (outage start [s], outage length [s])
class ImuOutageUnderTheLidar : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(ImuOutageUnderTheLidar, RestartsOnceFromTheFirstScanAfterIt) {
  const auto [start_s, length_s] = GetParam();
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = start_s + length_s + 3.0;
  SceneSimulator simulator(make_scene('a'), sim);
  Estimator est(EstimatorConfig::load_file("configs/lio.yaml"), simulator.calib());
  test::ImuOutage feed(est, simulator.calib(), start_s, start_s + length_s);
  simulator.run(feed);
  est.flush();
  test::expect_one_restart_for_the_outage(est.health(), feed);
  // The scans inside the outage were registered (outage_track.hpp), and the restart reports it.
  EXPECT_NE(est.health().last_event.find("tracked through it by"), std::string::npos)
      << est.health().last_event;
  ASSERT_FALSE(feed.results.empty());
  // The first scan after the outage places the restart state (not reported); the next one is.
  const TimeNs end_ns = s_to_ns(start_s + length_s);
  const auto after = std::find_if(feed.results.begin(), feed.results.end(),
                                  [&](const StateUpdate& r) { return r.t_ns >= end_ns; });
  ASSERT_NE(after, feed.results.end());
  const double scan_period_s = 0.1;
  EXPECT_LE(ns_to_s(after->t_ns - end_ns), 2.0 * scan_period_s + 1e-6);
  EXPECT_LT(feed.first_pose_aligned_rmse(), 0.05);
  EXPECT_LT(feed.first_pose_aligned_rotation_rmse_rad(), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Outages, ImuOutageUnderTheLidar,
                         ::testing::Values(std::make_pair(3.0, 1.0),   // the cart starts inside it
                                           std::make_pair(3.0, 4.0),   // from rest to 1 m/s
                                           std::make_pair(8.0, 2.0),   // at 1 m/s
                                           std::make_pair(20.0, 2.0),  // a 90° turn inside it
                                           std::make_pair(18.0, 6.0)   // 6 m and the turn
                                           ),
                         [](const ::testing::TestParamInfo<std::pair<double, double>>& info) {
                           return "At" + std::to_string(static_cast<int>(info.param.first)) +
                                  "sFor" + std::to_string(static_cast<int>(info.param.second)) +
                                  "s";
                         });

// With the flow fused: the flow readings of an outage's first second (kept, within
// max_stamp_lead_s of the last IMU sample) used to wait in the buffer and join the first state
// after the restart, seconds old. On scene b, through this 4.6 s outage, LIO + flow then
// restarted 19 times (91 over the fuzz's 28.7 s, seed 209). They now end `skipped`.
TEST(Outages, TheFlowReadingsOfAnOutageDoNotJoinTheStateAfterIt) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 21.0;
  SceneSimulator simulator(make_scene('b'), sim);
  Estimator est(EstimatorConfig::load_file("configs/liomo.yaml",
                                           {"use_range=false", "use_magnetometer=false"}),
                simulator.calib());
  test::ImuOutage feed(est, simulator.calib(), 13.675, 18.312);
  simulator.run(feed);
  est.flush();
  const Health& h = est.health();
  test::expect_one_restart_for_the_outage(h, feed);
  EXPECT_EQ(h.flow.received, h.flow.accounted());
  EXPECT_GT(h.flow.skipped, 0u);
  EXPECT_LT(feed.first_pose_aligned_rmse(), 0.05);
}

}  // namespace
}  // namespace lpvimo

// The Estimator over a long, weakly constrained stretch (a slow test: 100 s of scene c).
#include <gtest/gtest.h>

#include <cstdio>

#include "estimator_harness.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "lpvimo/sim/scenes.hpp"

namespace lpvimo {
namespace {

using test::Harness;
using test::lio_config;

// Scene c's court is degenerate along its long axis in the middle: only a pole, two boxes and
// the distant building constrain y there. Cutting that weak information off (the old rule)
// left y to the IMU and drifted by tens of metres within 100 s; using it must hold the ATE
// within the 0.5 % of the path that issue 7 asks for.
TEST(Estimator, LioThroughTheWeaklyConstrainedCourtOfSceneC) {
  SimulationConfig sim = SimulationConfig::defaults();
  sim.duration_s = 100.0;
  sim.camera = sim.mag = sim.flow = false;
  const SceneSimulator simulator(make_scene('c'), sim);
  Estimator est(lio_config(), simulator.calib());
  Harness h(est, simulator.calib());
  simulator.run(h);
  est.flush();
  ASSERT_TRUE(est.initialized()) << est.health().init_report;
  EXPECT_EQ(est.health().reinitializations, 0u) << est.health().last_event;
  const double rmse = h.first_pose_aligned_rmse(), path = h.truth_path_length_m();
  std::printf(
      "LIO on 100 s of scene c: %zu scans, path %.1f m, ATE RMSE %.3f m (%.2f %%), "
      "%llu scans with a degenerate direction\n",
      h.results.size(), path, rmse, 100.0 * rmse / path,
      static_cast<unsigned long long>(est.health().lidar_frontend.degenerate_scans));
  EXPECT_GT(path, 80.0);
  EXPECT_LT(rmse, 0.005 * path);
}

}  // namespace
}  // namespace lpvimo

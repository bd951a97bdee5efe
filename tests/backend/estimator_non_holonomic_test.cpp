// The non-holonomic constraint in the Estimator (aiding/non_holonomic_factor.hpp,
// docs/factors.md §12) on the simulated cart of scene a, the IMU alone.
#include <gtest/gtest.h>

#include <cstdio>

#include "visual_run.hpp"

namespace lpvimo {
namespace {

// 20 s of scene a (3.3 s at rest, then about 15 m of driving and a turn) with the IMU alone:
// the static window cannot tell the accelerometer's horizontal turn-on bias from a tilt, and
// the velocity drifts with it. The cart's wheels do not slip, so the constraint holds the
// sideways and vertical velocity, and what is left is the error along the path.
TEST(EstimatorNonHolonomic, HoldsTheSidewaysDriftOfTheImuAloneOnACart) {
  SimulationConfig sim_cfg = test::camera_imu_only(20.0);
  sim_cfg.camera = false;
  const SceneSimulator sim(make_scene('a'), sim_cfg);
  test::Recording data;
  sim.run(data);
  const test::VisualRun free = test::run(data, sim.calib(), false);
  const test::VisualRun held = test::run(data, sim.calib(), false, [](EstimatorConfig& c) {
    c.non_holonomic.enabled = true;  // the simulator's rig: body = vehicle frame
  });
  std::printf("path %.1f m: IMU alone %.3f m, with the constraint %.3f m (%llu constraints)\n",
              free.path_m, free.rmse_m, held.rmse_m,
              static_cast<unsigned long long>(held.health.non_holonomic_constraints));
  EXPECT_EQ(free.health.non_holonomic_constraints, 0u);
  // A state every 0.2 s from the end of the 1 s static window, all but the first constrained.
  EXPECT_GT(held.health.non_holonomic_constraints, 80u);
  EXPECT_EQ(held.health.reinitializations, 0u);
  // Measured (seed 1, configs/vio.yaml without the camera): 1.080 m alone, 0.086 m with it.
  EXPECT_LT(held.rmse_m, 0.25 * free.rmse_m);
}

}  // namespace
}  // namespace lpvimo

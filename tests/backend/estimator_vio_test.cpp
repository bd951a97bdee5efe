// The visual-inertial configuration against the same IMU without the camera, on the simulator
// (docs/backend.md §"Visual landmarks"). About 20 s in Release: labelled slow.
#include <gtest/gtest.h>

#include <cstdio>

#include "visual_run.hpp"

namespace lpvimo {
namespace {

using test::camera_imu_only;

// 14 s of scene a (3.3 s at rest, then about 9 m of driving): the camera's landmarks and the
// still-image zero-velocity updates hold what the IMU alone lets drift away quadratically.
TEST(EstimatorVisual, TheCameraHoldsTheDriftOfTheImuAlone) {
  const SceneSimulator sim(make_scene('a'), camera_imu_only(14.0));
  test::Recording data;
  sim.run(data);
  const test::VisualRun vio = test::run(data, sim.calib(), true);
  const test::VisualRun imu = test::run(data, sim.calib(), false);
  const VisionHealth& v = vio.health.vision;
  std::printf(
      "path %.1f m: VIO %.3f m, IMU alone %.3f m; frames %llu, landmarks %llu, factors "
      "%llu, outliers %llu\n",
      vio.path_m, vio.rmse_m, imu.rmse_m, static_cast<unsigned long long>(v.frames_tracked),
      static_cast<unsigned long long>(v.landmarks_created),
      static_cast<unsigned long long>(v.factors_added),
      static_cast<unsigned long long>(v.landmarks_outliers));
  EXPECT_EQ(vio.health.reinitializations, 0u);
  EXPECT_GT(v.landmarks_created, 100u);
  EXPECT_EQ(vio.health.camera.rejected_invalid + vio.health.camera.rejected_order, 0u);
  // Measured (seed 1): VIO 0.105 m over 9.3 m, the IMU alone 0.254 m (both with the vertical
  // accelerometer bias from the static window, configs/vio.yaml; without it 0.074 and 2.99 m).
  EXPECT_LT(vio.rmse_m, 0.5 * imu.rmse_m);
  EXPECT_LT(vio.rmse_m, 0.015 * vio.path_m);
  EXPECT_GT(v.zero_velocity_updates, 5u);  // the 3.3 s at rest are held by the image
  // Without use_camera every frame is counted as not configured, none disappears.
  EXPECT_EQ(imu.health.camera.ignored, imu.health.camera.received);
  EXPECT_GT(imu.health.camera.received, 100u);
}

}  // namespace
}  // namespace lpvimo

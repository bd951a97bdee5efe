// The visual-inertial configuration against the same IMU without the camera, on the simulator
// (docs/backend.md §"Visual landmarks"). About 30 s in Release: labelled slow.
#include <gtest/gtest.h>

#include <algorithm>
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
  // Measured (seed 1, configs/vio.yaml: the forward-backward KLT check and the gyro bias from
  // the static window): VIO 0.084 m over 9.3 m, the IMU alone 0.259 m. With the check alone
  // 0.146 m, before either 0.105 m (IMU alone 0.254 m).
  EXPECT_LT(vio.rmse_m, 0.5 * imu.rmse_m);
  EXPECT_LT(vio.rmse_m, 0.015 * vio.path_m);
  EXPECT_GT(v.zero_velocity_updates, 5u);  // the 3.3 s at rest are held by the image
  // Without use_camera every frame is counted as not configured, none disappears.
  EXPECT_EQ(imu.health.camera.ignored, imu.health.camera.received);
  EXPECT_GT(imu.health.camera.received, 100u);
}

// 30 s of the multirotor flight g (take-off, then yaw swinging ±0.6 rad about the path). The
// tracks carry rotation errors of ~10⁻³ rad/s (docs/results.md §"The rotation the tracks
// imply"), ten times what the static start tells of the gyro bias: with the bias prior of
// ± 5·10⁻³ rad/s the window learns them as a bias and its attitude drifts; with the static
// window's bias and its standard error (initial_prior.gyro_bias_from_window, the preset) it
// stays near the IMU alone's. The outlier test's rotation from the gyro alone
// (camera.test_rotation_from_gyro) cut that loop before the prior did
// (docs/results.md §"A multirotor in the hall"); with the prior it changes little.
TEST(EstimatorVisual, InFlightTheAttitudeStaysNearTheGyrosWithTheStaticWindowsBias) {
  const SceneSimulator sim(make_scene('g'), camera_imu_only(30.0));
  test::Recording data;
  sim.run(data);
  const test::VisualRun preset = test::run(data, sim.calib(), true);
  const test::VisualRun loose = test::run(data, sim.calib(), true, [](EstimatorConfig& c) {
    c.initial_prior.gyro_bias_from_window = false;
  });
  const test::VisualRun gyro = test::run(
      data, sim.calib(), true, [](EstimatorConfig& c) { c.camera.test_rotation_from_gyro = true; });
  const test::VisualRun imu = test::run(data, sim.calib(), false);
  std::printf(
      "path %.1f m: rotation RMSE preset %.4f rad, loose bias prior %.4f rad, test rotation "
      "from the gyro %.4f rad, IMU alone %.4f rad; position %.3f / %.3f / %.3f / %.3f m\n",
      preset.path_m, preset.rotation_rmse_rad, loose.rotation_rmse_rad, gyro.rotation_rmse_rad,
      imu.rotation_rmse_rad, preset.rmse_m, loose.rmse_m, gyro.rmse_m, imu.rmse_m);
  // Measured (seed 1): 0.0114 / 0.0964 / 0.0069 / 0.0055 rad; 0.880 / 1.185 / 0.941 / 4.132 m.
  for (const test::VisualRun* r : {&preset, &loose, &gyro}) {
    EXPECT_EQ(r->health.reinitializations, 0u);
  }
  EXPECT_LT(preset.rotation_rmse_rad, 3.0 * imu.rotation_rmse_rad);
  EXPECT_LT(preset.rotation_rmse_rad, 0.5 * loose.rotation_rmse_rad);
  EXPECT_LT(gyro.rotation_rmse_rad, 3.0 * imu.rotation_rmse_rad);
  EXPECT_LT(preset.rmse_m, 0.5 * imu.rmse_m);
}

// A camera outage (a black image from 5 to 10 s: a lens cap, a dark tunnel) while the IMU
// takes a knock (a 0.8 m/s² lateral accelerometer offset for 1 s in it): the window comes out
// of the outage with a lateral velocity error of 0.9 m/s, and the first landmarks after it are
// triangulated on those poses, consistently with it. The velocity check
// (camera.velocity_check) finds it from the window's tracks with their depths free.
TEST(EstimatorVisual, AVelocityErrorCarriedThroughACameraOutageIsFoundFromTheTracks) {
  const SceneSimulator sim(make_scene('a'), camera_imu_only(14.0));
  test::Recording data;
  sim.run(data);
  struct Outage : test::Harness {
    using Harness::Harness;
    void on_camera(const CameraFrame& f) override {
      const double t = ns_to_s(f.t_ns);
      if (t < 5.0 || t > 10.0) return Harness::on_camera(f);
      CameraFrame dark = f;
      std::fill(dark.image.data.begin(), dark.image.data.end(), 0);
      Harness::on_camera(dark);
    }
    void on_imu(const ImuSample& s) override {
      ImuSample knocked = s;
      const double t = ns_to_s(s.t_ns);
      if (t >= 6.0 && t < 7.0) knocked.acc_mps2.y() += 0.8;
      Harness::on_imu(knocked);
    }
  };
  auto run = [&](bool check) {
    EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
    cfg.camera.velocity_check.enabled = check;
    Estimator est(cfg, sim.calib());
    Outage h(est, sim.calib());
    data.replay(h);
    est.flush();
    // After the outage: the largest velocity error, and the error of the displacement over
    // the last 3 s (what a velocity error does to the path from then on).
    double v_err = 0.0;
    const StateUpdate* at11 = nullptr;
    for (const StateUpdate& r : h.results) {
      const double t = ns_to_s(r.t_ns);
      if (t < 11.0) continue;
      if (!at11) at11 = &r;
      v_err = std::max(v_err, (r.state.v_w - h.truth_at(r.t_ns).v_w).norm());
    }
    const StateUpdate& end = h.results.back();
    const double drift_m = ((end.state.p_w_b - at11->state.p_w_b) -
                            (h.truth_at(end.t_ns).p_w_b - h.truth_at(at11->t_ns).p_w_b))
                               .norm();
    const VisionHealth& v = est.health().vision;
    std::printf(
        "velocity check %d: %.3f m, after 11 s largest velocity error %.3f m/s, displacement "
        "error %.3f m; corrections %llu of %llu checks, blind %llu times for %.1f s\n",
        check, h.first_pose_aligned_rmse(), v_err, drift_m,
        static_cast<unsigned long long>(v.velocity_corrections),
        static_cast<unsigned long long>(v.velocity_checks),
        static_cast<unsigned long long>(v.blind_episodes), v.blind_s);
    return std::make_pair(v_err, drift_m);
  };
  const auto [verr_off, drift_off] = run(false);
  const auto [verr_on, drift_on] = run(true);
  EXPECT_LT(verr_on, 0.5 * verr_off);
  EXPECT_LT(drift_on, 0.5 * drift_off);
}

// A cart that stops on a ramp (scene a's hump, up 0.3 m over 3 m: 5.7°): at its second rest
// the body is pitched against the first, so the specific force at rest differs from the first
// rest's by g·sin 5.7° ≈ 1 m/s². The zero-velocity test's IMU part compares the mean specific
// force with the last rest's carried into the present body frame by the estimated attitudes;
// compared with the first rest's raw reading (the code before), the final rest got 0 updates.
TEST(EstimatorVisual, ACartThatStopsOnARampIsHeldAtRestThere) {
  Scene scene = make_scene('a');
  scene.waypoints = {{1, -2}, {7.5, -2}};  // onto the ramp's up slope (x 6 → 9 m)
  const SceneSimulator sim(scene, camera_imu_only(0.0));
  test::Recording data;
  sim.run(data);
  const EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
  Estimator est(cfg, sim.calib());
  test::Harness h(est, sim.calib());
  std::vector<std::pair<TimeNs, std::uint64_t>> zupts;  // the count after each state
  est.set_update_callback([&](const StateUpdate& r) {
    h.results.push_back(r);
    zupts.emplace_back(r.t_ns, est.health().vision.zero_velocity_updates);
  });
  data.replay(h);
  est.flush();
  // The final rest: from the last truth sample that moves.
  TimeNs stop_ns = h.truth.back().t_ns;
  for (auto it = h.truth.rbegin(); it != h.truth.rend() && it->v_w.norm() < 1e-6; ++it) {
    stop_ns = it->t_ns;
  }
  const double pitch_deg = std::asin(-h.truth.back().R_w_b()(2, 0)) * 180.0 / M_PI;
  std::uint64_t before_stop = 0;
  for (const auto& [t, n] : zupts) {
    if (t <= stop_ns) before_stop = n;
  }
  const std::uint64_t at_final_rest = zupts.back().second - before_stop;
  const double rest_s = ns_to_s(h.truth.back().t_ns - stop_ns);
  std::printf("final rest %.1f s at pitch %.2f deg: %llu zero-velocity updates (%llu before)\n",
              rest_s, pitch_deg, static_cast<unsigned long long>(at_final_rest),
              static_cast<unsigned long long>(before_stop));
  EXPECT_GT(std::abs(pitch_deg), 4.0);  // the scenario: a rest at another tilt
  EXPECT_GT(before_stop, 5u);           // the first rest is held
  EXPECT_GE(at_final_rest, 5u);         // and so is the second
  EXPECT_EQ(est.health().reinitializations, 0u);
}

// With a 20 Hz camera and 5 Hz states two or three frames attach to each state. A track seen
// in one of them and lost in the next used to be dropped before the state's fusion, with the
// observations that would have made it a landmark: 285 landmarks over these 12 s, 304 with
// them kept until after the fusion (the same run before and after the change, 2026-12-25).
TEST(EstimatorVisual, ATrackEndingAmongAStatesFramesStillBringsItsObservations) {
  SimulationConfig sc = test::camera_imu_only(12.0);
  sc.camera_config.rate_hz = 20.0;
  const SceneSimulator sim(make_scene('a'), sc);
  test::Recording data;
  sim.run(data);
  const test::VisualRun vio = test::run(data, sim.calib(), true);
  const VisionHealth& v = vio.health.vision;
  std::printf("20 Hz camera, 5 Hz states: %llu landmarks, %llu factors, ATE %.4f m\n",
              static_cast<unsigned long long>(v.landmarks_created),
              static_cast<unsigned long long>(v.factors_added), vio.rmse_m);
  EXPECT_EQ(vio.health.reinitializations, 0u);
  EXPECT_GE(v.landmarks_created, 295u);
}

}  // namespace
}  // namespace lpvimo

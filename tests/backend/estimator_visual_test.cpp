// The Estimator with the camera (docs/backend.md §"Visual landmarks"): the camera's input
// checks, and a short visual-inertial run (the long comparison: estimator_vio_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/dataset_reader.hpp"
#include "test_data.hpp"
#include "visual_run.hpp"

namespace lpvimo {
namespace {

// 5 s of scene a: 3.3 s at rest, then the start of the drive.
TEST(EstimatorVisual, AShortRunHoldsTheRestAndMakesLandmarks) {
  const SceneSimulator sim(make_scene('a'), test::camera_imu_only(5.0));
  test::Recording data;
  sim.run(data);
  const test::VisualRun vio = test::run(data, sim.calib(), true);
  const VisionHealth& v = vio.health.vision;
  std::printf("VIO %.4f m over %.2f m; landmarks %llu, zero-velocity updates %llu\n", vio.rmse_m,
              vio.path_m, static_cast<unsigned long long>(v.landmarks_created),
              static_cast<unsigned long long>(v.zero_velocity_updates));
  EXPECT_EQ(vio.health.reinitializations, 0u);
  EXPECT_GT(v.zero_velocity_updates, 5u);
  EXPECT_GT(v.landmarks_created, 10u);
  EXPECT_GT(v.factors_added, 50u);
  const SensorHealth& c = vio.health.camera;
  EXPECT_EQ(c.used + c.skipped + c.unprocessed, c.received);  // every frame accounted for
  EXPECT_LT(vio.rmse_m, 0.05);
  EXPECT_EQ(v.blind_episodes, 0u);  // held at rest, then landmarks
  EXPECT_EQ(c.status, SubsystemStatus::kOk);
}

// The messages of a recording up to a stamp (sensor clock), to a harness.
struct UpTo : DatasetConsumer {
  UpTo(DatasetConsumer& to, TimeNs end_ns) : to(to), end_ns(end_ns) {}
  DatasetConsumer& to;
  TimeNs end_ns;
  void on_imu(const ImuSample& s) override {
    if (s.t_ns <= end_ns) to.on_imu(s);
  }
  void on_camera(const CameraFrame& f) override {
    if (f.t_ns <= end_ns) to.on_camera(f);
  }
  void on_ground_truth(const GroundTruthSample& g) override {
    if (g.state.t_ns <= end_ns) to.on_ground_truth(g);
  }
};

// The real EuRoC V1_01 start: the MAV stands on the floor (the mocap moves by < 3 mm) with its
// motors running, so the IMU vibrates with σ ≈ 1 m/s² and the mean specific force between two
// frames changes by 0.1-0.3 m/s²; the images stand still (median track motion 0.02-0.07 px).
// No track has parallax, so only the zero-velocity update holds the position. With the
// IMU test at the fixed 0.05 m/s² (zupt_acc_noise_sigmas 0, the code before) it held one state
// and the estimate ran 0.31 m away in 3.8 s; allowing for the vibration holds it (8 mm).
TEST(EstimatorVisual, TheRealEuRocStartIsHeldAtRestWithTheMotorsRunning) {
  LPVIMO_REQUIRE_DATA(root, "euroc_v101");
  const DatasetReader data(root);
  // The static window ends 1 s after the first IMU sample; the take-off comes 4.2 s later.
  const TimeNs end_ns = data.imu().front().t_ns + s_to_ns(4.8);
  auto run = [&](double noise_sigmas) {
    EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
    cfg.camera.tracker.use_dop = cfg.camera.tracker.use_aop = false;  // a gray camera
    cfg.camera.zupt_acc_noise_sigmas = noise_sigmas;
    Estimator est(cfg, data.calib());
    test::Harness h(est, data.calib());
    UpTo feed(h, end_ns);
    data.replay(feed);
    est.flush();
    const Eigen::Vector3d moved_m =
        h.results.back().T_w_b.translation() - h.results.front().T_w_b.translation();
    std::printf(
        "zupt_acc_noise_sigmas %.0f: %zu states over %.2f s, moved %.4f m, %llu "
        "zero-velocity updates\n",
        noise_sigmas, h.results.size(), ns_to_s(h.results.back().t_ns - h.results.front().t_ns),
        moved_m.norm(), static_cast<unsigned long long>(est.health().vision.zero_velocity_updates));
    return std::make_pair(moved_m.norm(), est.health());
  };
  const auto [moved_m, health] = run(4.0);
  EXPECT_LT(moved_m, 0.02);
  EXPECT_GE(health.vision.zero_velocity_updates, 10u);
  EXPECT_EQ(health.reinitializations, 0u);
  EXPECT_GT(run(0.0).first, 0.1);
}

// The first frame of the camera over and over, with `noise_dn` of fresh read noise each time
// (0: a byte-for-byte repeat).
struct FrozenCamera : test::Harness {
  FrozenCamera(Estimator& est, const DatasetCalib& calib, double noise_dn)
      : Harness(est, calib), noise_dn(noise_dn) {}
  double noise_dn;
  std::optional<ImageU8> first;
  std::mt19937 rng{4};
  void on_camera(const CameraFrame& f) override {
    if (!first) first = f.image;
    CameraFrame frozen = f;
    frozen.image = *first;
    if (noise_dn > 0.0) {
      std::normal_distribution<double> noise(0.0, noise_dn);
      for (std::uint8_t& px : frozen.image.data) {
        px = static_cast<std::uint8_t>(std::clamp(px + std::lround(noise(rng)), 0L, 255L));
      }
    }
    Harness::on_camera(frozen);
  }
};

// A camera driver that repeats its last frame: refused frame by frame and said why (a real
// sensor's noise never repeats a frame byte for byte), not read as a still scene.
TEST(EstimatorVisual, ARepeatedFrameIsRefusedAsAStuckCamera) {
  const SceneSimulator sim(make_scene('a'), test::camera_imu_only(5.0));
  test::Recording data;
  sim.run(data);
  Estimator est(EstimatorConfig::load_file("configs/vio.yaml"), sim.calib());
  FrozenCamera h(est, sim.calib(), 0.0);
  data.replay(h);
  est.flush();
  const SensorHealth& c = est.health().camera;
  EXPECT_GT(c.received, 20u);
  EXPECT_EQ(c.rejected_invalid, c.received - 1);
  EXPECT_NE(c.last_error.find("identical to the previous one"), std::string::npos);
  EXPECT_EQ(est.health().vision.zero_velocity_updates, 0u);
}

// A camera whose image freezes but keeps its noise (a stuck exposure, a lens cap in light)
// gives tracks without parallax: once the cart drives, nothing constrains the window and the
// camera is reported blind.
TEST(EstimatorVisual, AFrozenImageWhileDrivingIsReportedBlind) {
  const SceneSimulator sim(make_scene('a'), test::camera_imu_only(9.0));
  test::Recording data;
  sim.run(data);
  Estimator est(EstimatorConfig::load_file("configs/vio.yaml"), sim.calib());
  FrozenCamera h(est, sim.calib(), 1.0);  // 1 DN of read noise
  data.replay(h);
  est.flush();
  const VisionHealth& v = est.health().vision;
  std::printf(
      "frozen image: zero-velocity updates %llu, landmarks %llu, blind %llu times for %.1f s, "
      "velocity corrections %llu\n",
      static_cast<unsigned long long>(v.zero_velocity_updates),
      static_cast<unsigned long long>(v.landmarks_created),
      static_cast<unsigned long long>(v.blind_episodes), v.blind_s,
      static_cast<unsigned long long>(v.velocity_corrections));
  EXPECT_GT(v.zero_velocity_updates, 5u);  // the rest is still held (3.3 s)
  EXPECT_EQ(v.blind_episodes, 1u);         // then 5.7 s of driving past a still image
  EXPECT_NEAR(v.blind_s, 5.7, 0.5);        // from the last update at rest to the end
  EXPECT_EQ(est.health().camera.status, SubsystemStatus::kDegraded);
}

// A camera that sends no frames for a while: [from_s, to_s) of the sensor clock dropped.
struct CameraGap : test::Harness {
  CameraGap(Estimator& est, const DatasetCalib& calib, double from_s, double to_s)
      : Harness(est, calib), from_ns(s_to_ns(from_s)), to_ns(s_to_ns(to_s)) {}
  TimeNs from_ns, to_ns;
  void on_camera(const CameraFrame& f) override {
    if (f.t_ns < from_ns || f.t_ns >= to_ns) Harness::on_camera(f);
  }
};

// 12 s of scene a (3.3 s at rest, then driving), rendered once for the camera-gap tests.
struct SceneA12s {
  SceneA12s() : sim(make_scene('a'), test::camera_imu_only(12.0)) { sim.run(data); }
  SceneSimulator sim;
  test::Recording data;
};
const SceneA12s& scene_a_12s() {
  static const SceneA12s s;
  return s;
}

// A state without frames used to skip the camera altogether: with the gyro's rotation as the
// outlier test's prior (test_rotation_from_gyro) the next frame then asked the IMU for a
// rotation from an older state's stamp, outside the samples it was given, and the window was
// reinitialized (one per gap; with a camera slower than the states, nearly one per frame).
TEST(EstimatorVisual, ACameraGapKeepsTheWindowWithTheGyrosRotation) {
  const SceneA12s& a = scene_a_12s();
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
  cfg.camera.test_rotation_from_gyro = true;
  Estimator est(cfg, a.sim.calib());
  CameraGap h(est, a.sim.calib(), 6.0, 6.45);
  a.data.replay(h);
  est.flush();
  EXPECT_EQ(est.health().reinitializations, 0u) << est.health().last_event;
  EXPECT_GT(est.health().vision.landmarks_created, 10u);
  EXPECT_LT(h.first_pose_aligned_rmse(), 0.1);
}

// A camera that stops sending frames was never reported blind (the blind timer ran only on
// frames): the VIO went on on the IMU alone with the camera's status ok. Frames end at 5 s; the
// window's landmarks last until their anchors leave it (3 s), then blind_after_s (3 s) passes.
TEST(EstimatorVisual, ACameraThatStopsSendingIsReportedBlind) {
  const SceneA12s& a = scene_a_12s();
  Estimator est(EstimatorConfig::load_file("configs/vio.yaml"), a.sim.calib());
  CameraGap h(est, a.sim.calib(), 5.0, 1e9);
  a.data.replay(h);
  est.flush();
  const VisionHealth& v = est.health().vision;
  EXPECT_EQ(v.blind_episodes, 1u);
  EXPECT_EQ(est.health().camera.status, SubsystemStatus::kDegraded);
  EXPECT_EQ(v.active_landmarks, 0);
}

// A velocity correction removes every landmark of the window (triangulated on the poses before
// it) to make it again on the corrected poses; the landmarks of tracks that had already ended
// used to be left out and were lost, about half of the window's each time.
TEST(EstimatorVisual, AVelocityCorrectionTriangulatesTheWindowsLandmarksAgain) {
  const SceneA12s& a = scene_a_12s();
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
  VisualConfig::VelocityCheck& check = cfg.camera.velocity_check;
  check.enabled = true;  // corrections forced at small velocity errors
  check.min_correction_mps = 0.02;
  check.min_chi2 = 0.0;
  check.max_sigma_mps = 1.0;
  Estimator est(cfg, a.sim.calib());
  test::Harness h(est, a.sim.calib());
  std::uint64_t corrections = 0;
  int landmarks = 0;
  double kept = 0.0;
  int corrected_states = 0;
  est.set_update_callback([&](const StateUpdate&) {
    const VisionHealth& v = est.health().vision;
    if (v.velocity_corrections > corrections && landmarks > 0) {
      kept += static_cast<double>(v.active_landmarks) / landmarks;
      ++corrected_states;
    }
    corrections = v.velocity_corrections;
    landmarks = v.active_landmarks;
  });
  a.data.replay(h);
  est.flush();
  std::printf("%d states with a velocity correction, landmarks kept %.2f on average\n",
              corrected_states, corrected_states ? kept / corrected_states : 0.0);
  ASSERT_GE(corrected_states, 3);
  EXPECT_GT(kept / corrected_states, 1.0);  // 0.75 before, 1.37 after (2026-12-25)
}

// The hall f at rest (its first 3.2 s): the strongest corners of its smooth surfaces are weak,
// and their tracks jitter by 0.35-0.5 px per frame at the median while a tenth of them stand
// still (below 0.06 px): the median test never sees the rest, a low quantile does.
TEST(EstimatorVisual, AJitteryRestIsHeldByALowQuantileOfTheTrackMotions) {
  const SceneSimulator sim(make_scene('f'), test::camera_imu_only(3.2));
  test::Recording data;
  sim.run(data);
  auto run = [&](double quantile) {
    EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
    cfg.camera.zupt_motion_quantile = quantile;
    Estimator est(cfg, sim.calib());
    test::Harness h(est, sim.calib());
    data.replay(h);
    est.flush();
    return std::make_pair(est.health().vision.zero_velocity_updates,
                          h.results.back().state.v_w.norm());
  };
  const auto [median_updates, median_speed] = run(0.5);
  const auto [low_updates, low_speed] = run(0.1);
  std::printf("zero-velocity updates: median %llu (speed %.3f m/s), 0.1 quantile %llu (%.3f)\n",
              static_cast<unsigned long long>(median_updates), median_speed,
              static_cast<unsigned long long>(low_updates), low_speed);
  // Measured (seed 1): median 0 updates, 0.011 m/s at the end; 0.1 quantile 11, 0.003 m/s.
  EXPECT_EQ(median_updates, 0u);
  EXPECT_GT(low_updates, 5u);
  EXPECT_LT(low_speed, 0.5 * median_speed);
}

TEST(EstimatorVisual, FramesOfTheWrongSizeOrOrderAreRejectedWithAReason) {
  const SceneSimulator sim(make_scene('a'), test::camera_imu_only(1.0));
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
  const DatasetCalib calib = sim.calib();
  Estimator est(cfg, calib);
  const CameraCalib& cam = *calib.cam;
  CameraFrame f;
  f.t_ns = 1'000'000'000;
  f.image = ImageU8(cam.width / 2, cam.height, 1);
  EXPECT_EQ(est.add_polarization_image(f), MessageStatus::kRejectedInvalid);
  EXPECT_NE(est.health().camera.last_error.find("the calibration says"), std::string::npos);
  f.image = ImageU8(cam.width, cam.height, 1);
  EXPECT_EQ(est.add_polarization_image(f), MessageStatus::kAccepted);
  EXPECT_EQ(est.add_polarization_image(f), MessageStatus::kRejectedOrder);
  f.t_ns -= 1000;
  EXPECT_EQ(est.add_polarization_image(f), MessageStatus::kRejectedOrder);
  EXPECT_EQ(est.health().camera.rejected_order, 2u);

  // A gray camera cannot feed the DoP / AoP channels.
  DatasetCalib gray = calib;
  gray.cam->polarization_mosaic = false;
  EXPECT_THROW(Estimator(cfg, gray), ConfigError);
  DatasetCalib none = calib;
  none.cam.reset();
  EXPECT_THROW(Estimator(cfg, none), ConfigError);
}

// The camera presets load and say what their comments say.
TEST(EstimatorVisual, TheCameraPresetsLoad) {
  const EstimatorConfig vio = EstimatorConfig::load_file("configs/vio.yaml");
  EXPECT_TRUE(vio.use_camera);
  EXPECT_FALSE(vio.use_lidar);
  EXPECT_TRUE(vio.camera.tracker.use_dop && vio.camera.tracker.use_aop);
  const EstimatorConfig full = EstimatorConfig::load_file("configs/lpvimo.yaml");
  EXPECT_TRUE(full.use_camera && full.use_lidar && full.use_magnetometer && full.use_flow &&
              full.use_range);
  EXPECT_DOUBLE_EQ(full.camera.tracker.quality_level, 0.01);
  const EstimatorConfig lvi = EstimatorConfig::load_file("configs/lvi.yaml");
  EXPECT_TRUE(lvi.use_camera && lvi.use_lidar);
  EXPECT_FALSE(lvi.use_magnetometer || lvi.use_flow || lvi.use_range);
  EXPECT_FALSE(lvi.camera.tracker.use_dop || lvi.camera.tracker.use_aop);
  // A correction bound below the threshold would make the velocity check do nothing.
  EXPECT_THROW(EstimatorConfig::load_file("configs/vio.yaml",
                                          {"camera.velocity_check.min_correction_mps=10",
                                           "camera.velocity_check.max_correction_mps=1"}),
               ConfigError);
}

// The paper's "Harsh" rows are the presets with one override (lpvimo_run --set).
TEST(EstimatorVisual, APresetTakesCommandLineOverrides) {
  const EstimatorConfig harsh = EstimatorConfig::load_file(
      "configs/lpvimo.yaml", {"camera.tracker.quality_level=0.9", "window.size=12"});
  EXPECT_DOUBLE_EQ(harsh.camera.tracker.quality_level, 0.9);
  EXPECT_EQ(harsh.window.size, 12);
  EXPECT_TRUE(harsh.camera.tracker.use_dop);  // the rest as in the file
  EXPECT_THROW(EstimatorConfig::load_file("configs/lpvimo.yaml", {"camera.trackr.use_dop=false"}),
               ConfigError);  // a typo is an unknown key
  EXPECT_THROW(EstimatorConfig::load_file("configs/lpvimo.yaml", {"window.size=many"}),
               ConfigError);
  EXPECT_THROW(
      EstimatorConfig::load_file("configs/lpvimo.yaml", {"camera.zupt_motion_quantile=1.5"}),
      ConfigError);
}

}  // namespace
}  // namespace lpvimo

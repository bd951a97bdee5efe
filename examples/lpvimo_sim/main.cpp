// lpvimo_sim: simulates one of the paper's scenes and writes a dataset folder
// (docs/dataset-format.md), the scene pictures and its statistics (docs/scenes.md).
//
//   lpvimo_sim --scene a|b|c|d|e|f|g --out DIR [--seed N] [--duration S]
//              [--cam-width W --cam-height H --cam-rate HZ] [--paper-camera] [--no-write]
//              [--lidar-calib-error-deg X,Y,Z] [--lidar-ring-error ELEV_DEG,RANGE_M] ...
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/dataset_writer.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "scene_pictures.hpp"
#include "scene_statistics.hpp"

namespace {
// Counts messages without writing them (--no-write).
struct NullConsumer : lpvimo::DatasetConsumer {};

const char* rig_name(lpvimo::RigConfig::Kind kind) {
  switch (kind) {
    case lpvimo::RigConfig::Kind::kCart:
      return "wheeled cart";
    case lpvimo::RigConfig::Kind::kHandHeld:
      return "hand-held";
    case lpvimo::RigConfig::Kind::kMultirotor:
      return "multirotor";
  }
  return "?";
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "lpvimo_sim: simulated LiDAR / polarization camera / IMU / magnetometer / optical-flow "
      "dataset"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string scene_id = "a", out_dir;
  std::uint64_t seed = 1;
  double duration_s = 0.0;
  lpvimo::SimulationConfig cfg = lpvimo::SimulationConfig::defaults();
  bool paper_camera = false, no_write = false, no_camera = false, no_lidar = false;
  double degenerate_threshold = 0.01;
  app.add_option(
         "--scene", scene_id,
         "scene a, b, c, d, e, f or g (f: the low-texture hall, g: f flown by a multirotor)")
      ->required()
      ->check(CLI::IsMember({"a", "b", "c", "d", "e", "f", "g"}));
  app.add_option("--out", out_dir, "output dataset folder")->required();
  app.add_option("--seed", seed, "random seed (noise only; the geometry is fixed per scene)");
  app.add_option("--duration", duration_s, "stop after S seconds (0 = whole path)");
  app.add_option("--cam-width", cfg.camera_config.width, "mosaic width [px] (even)");
  app.add_option("--cam-height", cfg.camera_config.height, "mosaic height [px] (even)");
  app.add_option("--cam-rate", cfg.camera_config.rate_hz, "camera rate [Hz]");
  app.add_flag("--paper-camera", paper_camera, "the paper's 2448x2048 at 20 Hz (slow, large)");
  app.add_option("--imu-rate", cfg.imu_config.rate_hz, "IMU rate [Hz]");
  app.add_flag("--flow-angular", cfg.flow_config.angular, "flow0 as raw angular flow + range0");
  app.add_flag("--pixel-rays", cfg.camera_config.pixel_rays,
               "one camera ray per polarizer pixel (default: one per 2x2 superpixel)");
  bool camera_noise_free = false;
  app.add_flag("--camera-noise-free", camera_noise_free,
               "no shot or read noise on the camera (the ideal quantized intensities)");
  app.add_flag("--no-camera", no_camera, "no camera frames");
  app.add_flag("--no-lidar", no_lidar, "no LiDAR scans");
  app.add_flag("--no-write", no_write, "stream to statistics only, write no dataset");
  std::vector<double> lidar_calib_error_deg;
  app.add_option("--lidar-calib-error-deg", lidar_calib_error_deg,
                 "rotation error X,Y,Z [deg] (body frame) of the LiDAR extrinsic written to "
                 "calib.yaml; the data keep the true one")
      ->expected(3)
      ->delimiter(',');
  std::vector<double> lidar_ring_error;
  app.add_option("--lidar-ring-error", lidar_ring_error,
                 "per-ring intrinsic residuals ELEV_DEG,RANGE_M: σ of each ring's elevation "
                 "[deg] and range offset [m], drawn per seed, unknown to the estimator")
      ->expected(2)
      ->delimiter(',');
  app.add_option("--degenerate-threshold", degenerate_threshold,
                 "lambda_min per point below which a scan counts as degenerate");
  CLI11_PARSE(app, argc, argv);
  if (camera_noise_free) cfg.camera_config.noise = false;
  if (paper_camera) {
    cfg.camera_config.width = 2448;
    cfg.camera_config.height = 2048;
    cfg.camera_config.rate_hz = 20.0;
  }
  if (!lidar_calib_error_deg.empty()) {
    cfg.lidar_mount.calib_rotation_error_rad =
        Eigen::Vector3d(lidar_calib_error_deg[0], lidar_calib_error_deg[1],
                        lidar_calib_error_deg[2]) *
        (M_PI / 180.0);
  }
  if (!lidar_ring_error.empty()) {
    cfg.lidar_config.ring_elevation_error_deg = lidar_ring_error[0];
    cfg.lidar_config.ring_range_offset_m = lidar_ring_error[1];
  }
  cfg.seed = seed;
  cfg.duration_s = duration_s;
  cfg.camera = !no_camera;
  cfg.lidar = !no_lidar;
  try {
    namespace fs = std::filesystem;
    fs::create_directories(out_dir);
    const auto wall0 = std::chrono::steady_clock::now();
    auto wall = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    };
    lpvimo::SceneSimulator sim(lpvimo::make_scene(scene_id[0]), cfg);
    const double t_total = lpvimo::ns_to_s(sim.t_end_ns());
    const double paper_m = sim.scene().paper_length_m;
    const std::string paper = paper_m > 0
                                  ? "paper " + std::to_string(static_cast<int>(paper_m)) + " m"
                                  : "not in the paper";
    std::printf("[lpvimo_sim] scene %c: %s\n  path %.1f m (%s), %.1f s simulated, rig %s\n",
                scene_id[0], sim.scene().description.c_str(), sim.path().length_m(), paper.c_str(),
                t_total, rig_name(sim.scene().rig.kind));
    std::fflush(stdout);

    lpvimo::SceneStatistics stats;
    sim.on_lidar_stats = [&](lpvimo::TimeNs t, const lpvimo::LidarScanStats& s) {
      stats.add_scan(t, (sim.path().at(t).T_w_b * cfg.lidar_mount.T_b_s).translation(), s);
    };
    sim.on_render = [&](const lpvimo::CameraFrame&, const lpvimo::PolarizationRender& r) {
      stats.add_render(r);
    };
    sim.on_progress = [&](double f) {
      std::printf("  %3.0f %%  sim %.1f / %.1f s  wall %.1f s\n", 100 * f, f * t_total, t_total,
                  wall());
      std::fflush(stdout);
    };
    lpvimo::SimulationStats counts;
    if (no_write) {
      NullConsumer null;
      counts = sim.run(null);
    } else {
      lpvimo::DatasetWriter writer(out_dir, sim.calib());
      counts = sim.run(writer);
      writer.finish();
    }
    const double wall_run = wall();

    // Pictures: the top view and the polarized RGB frame at mid-sequence.
    lpvimo::write_top_view((fs::path(out_dir) / "top_view.png").string(), sim.scene(), sim.path());
    const lpvimo::TimeNs t_mid = sim.t_end_ns() / 2;
    lpvimo::PolarizationRender render;
    std::mt19937_64 rng(seed);
    lpvimo::PolarizationCamera(cfg.camera_config)
        .capture(sim.scene().world, sim.path().at(t_mid).T_w_b * cfg.camera_mount.T_b_s,
                 lpvimo::ns_to_s(t_mid), rng, &render);
    lpvimo::write_polarized_rgb((fs::path(out_dir) / "polarized_rgb.png").string(), render);
    stats.write_lidar_csv((fs::path(out_dir) / "lidar_degeneracy.csv").string());

    std::ofstream y(fs::path(out_dir) / "scene_stats.yaml");
    y << "scene: " << scene_id << "\nseed: " << seed << "\npath_length_m: " << sim.path().length_m()
      << "\npaper_length_m: " << sim.scene().paper_length_m << "\nsimulated_s: " << t_total
      << "\nwall_s: " << wall_run << "\ncamera: [" << cfg.camera_config.width << ", "
      << cfg.camera_config.height << ", " << cfg.camera_config.rate_hz
      << "]\ncounts:\n  imu0: " << counts.imu << "\n  state_groundtruth_estimate0: " << counts.gt
      << "\n  mag0: " << counts.mag << "\n  flow0: " << counts.flow
      << "\n  flow_dropouts: " << counts.flow_dropouts << "\n  range0: " << counts.range
      << "\n  lidar0: " << counts.lidar << "\n  lidar_points: " << counts.lidar_points
      << "\n  lidar_missed: " << counts.lidar_missed << "\n  cam0: " << counts.camera << "\n"
      << stats.summary_yaml(degenerate_threshold);
    if (!lidar_ring_error.empty()) {
      // The residuals the estimator does not know, for whoever studies their effect.
      y << "lidar_ring_residuals:\n  elevation_deg: [";
      for (std::size_t r = 0; r < counts.lidar_ring_elevation_error_rad.size(); ++r) {
        y << (r ? ", " : "") << counts.lidar_ring_elevation_error_rad[r] * (180.0 / M_PI);
      }
      y << "]\n  range_offset_m: [";
      for (std::size_t r = 0; r < counts.lidar_ring_range_offset_m.size(); ++r) {
        y << (r ? ", " : "") << counts.lidar_ring_range_offset_m[r];
      }
      y << "]\n";
    }
    std::printf(
        "[lpvimo_sim] done in %.1f s wall (+ pictures %.1f s): %zu imu, %zu scans (%zu points, %zu "
        "missed),"
        " %zu frames, %zu mag, %zu flow (%zu dropouts)\n",
        wall_run, wall() - wall_run, counts.imu, counts.lidar, counts.lidar_points,
        counts.lidar_missed, counts.camera, counts.mag, counts.flow, counts.flow_dropouts);
    std::printf("%s", stats.summary_yaml(degenerate_threshold).c_str());
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::fprintf(stderr, "lpvimo_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}

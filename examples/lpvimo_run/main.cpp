// lpvimo_run: feeds a dataset folder through the Estimator in time order and writes the
// trajectory, keyframes, map, per-state timing, health and states (velocity, biases), and a
// summary.
//
//   lpvimo_run --dataset DIR --config configs/lio.yaml --out OUT
//   lpvimo_run ... --config configs/lpvimo.yaml --set camera.tracker.quality_level=0.9
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/eval/pose_trajectory.hpp"
#include "lpvimo/io/dataset_reader.hpp"
#include "lpvimo/io/pcd_io.hpp"
#include "lpvimo/io/trajectory_io.hpp"
#include "run_outputs.hpp"

namespace {

using Clock = std::chrono::steady_clock;  // for the timing report only

// Forwards every message to the estimator; counts what this configuration does not fuse so
// that no sensor disappears unreported.
class Feeder final : public lpvimo::DatasetConsumer {
 public:
  Feeder(lpvimo::Estimator& est, std::size_t total_imu, bool progress)
      : est_(est), total_imu_(total_imu), progress_(progress), t0_(Clock::now()) {}

  void on_imu(const lpvimo::ImuSample& s) override {
    if (first_ns_ < 0) first_ns_ = s.t_ns;
    last_ns_ = s.t_ns;
    est_.add_imu(s);
    ++imu_;
    if (progress_ && (imu_ % 2000 == 0 || imu_ == total_imu_)) print_progress();
  }
  void on_lidar(const lpvimo::LidarScan& scan) override { est_.add_lidar_scan(scan); }
  void on_mag(const lpvimo::MagSample& m) override { est_.add_magnetometer(m); }
  void on_flow(const lpvimo::FlowSample& f) override { est_.add_optical_flow(f); }
  void on_range(const lpvimo::RangeSample& r) override { est_.add_range(r); }
  void on_camera(const lpvimo::CameraFrame& f) override { est_.add_polarization_image(f); }
  // A file the dataset lists but that cannot be read: the run goes on without that message,
  // and summary.txt says how many were lost and why.
  void on_unreadable(const std::string& sensor, lpvimo::TimeNs /*t_ns*/,
                     const std::string& what) override {
    Unreadable& u = unreadable_[sensor];
    if (u.count++ == 0) std::fprintf(stderr, "\nlpvimo_run: %s (skipped)\n", what.c_str());
    u.last = what;
  }

  /// One line per sensor with unreadable files, empty if there were none.
  std::string unreadable_summary() const {
    std::string out;
    for (const auto& [sensor, u] : unreadable_) {
      out += "unreadable " + sensor + " files: " + std::to_string(u.count) + " (last: " + u.last +
             ")\n";
    }
    return out;
  }

  double data_duration_s() const { return lpvimo::ns_to_s(last_ns_ - first_ns_); }

 private:
  void print_progress() {
    const double frac = total_imu_ ? static_cast<double>(imu_) / total_imu_ : 1.0;
    const double wall = std::chrono::duration<double>(Clock::now() - t0_).count();
    const double sim = lpvimo::ns_to_s(last_ns_ - first_ns_);
    const int width = 40;
    const int filled = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r[%-*s] %5.1f%%  %7.1f s of data  %6.1fx real time", width,
                 std::string(filled, '#').c_str(), 100.0 * frac, sim, wall > 0 ? sim / wall : 0.0);
    if (imu_ == total_imu_) std::fprintf(stderr, "\n");
  }

  lpvimo::Estimator& est_;
  std::size_t total_imu_;
  bool progress_;
  Clock::time_point t0_;
  std::size_t imu_ = 0;
  lpvimo::TimeNs first_ns_ = -1, last_ns_ = 0;
  struct Unreadable {
    std::size_t count = 0;
    std::string last;
  };
  std::map<std::string, Unreadable> unreadable_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lpvimo_run: run the estimator over a dataset folder"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string dataset, config_path, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  app.add_option("--dataset", dataset, "dataset folder (docs/dataset-format.md)")->required();
  app.add_option("--config", config_path, "estimator config (configs/*.yaml)")->required();
  app.add_option("--out", out_dir, "output folder (created)")->required();
  app.add_option("--set", overrides,
                 "KEY=VALUE overriding one config key, dotted (window.size=15); repeatable")
      ->expected(1)
      ->take_all();
  app.add_flag("--quiet", quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);

  try {
    const lpvimo::EstimatorConfig config =
        lpvimo::EstimatorConfig::load_file(config_path, overrides);
    const lpvimo::DatasetReader reader(dataset);
    std::filesystem::create_directories(out_dir);
    lpvimo::Estimator est(config, reader.calib());
    // The calibration's gravity is the recorder's (e.g. its g → m/s² factor); the estimator
    // uses the config's. A difference beyond the Earth's own spread (9.78-9.83) is worth a
    // word, since every state would carry it as an accelerometer bias.
    std::string gravity_note;
    if (std::abs(reader.calib().gravity_mps2 - config.imu.gravity_mps2) > 0.05) {
      gravity_note = "note: the dataset's calibration states gravity " +
                     std::to_string(reader.calib().gravity_mps2) +
                     " m/s^2, the config's imu.gravity_mps2 (used) is " +
                     std::to_string(config.imu.gravity_mps2) + "\n";
      std::cerr << "lpvimo_run: " << gravity_note;
    }

    lpvimo::PoseTrajectory trajectory;
    trajectory.name = "lpvimo";
    std::vector<double> scan_ms;
    lpvimo::run::TimingCsv timing(out_dir + "/timing.csv");
    lpvimo::run::HealthCsv health_csv(out_dir + "/health.csv");
    lpvimo::run::StatesCsv states_csv(out_dir + "/states.csv");
    lpvimo::run::MagnetometerCsv mag_csv(out_dir + "/magnetometer.csv");
    est.set_update_callback([&](const lpvimo::StateUpdate& r) {
      trajectory.push_back(r.t_ns, r.T_w_b);
      scan_ms.push_back(r.timing.total_ms);
      timing.write(r);
      health_csv.write(r, est.health());
      states_csv.write(r);
      if (r.magnetometer) mag_csv.write(*r.magnetometer);
    });

    Feeder feeder(est, reader.imu().size(), !quiet);
    const auto t0 = Clock::now();
    reader.replay(feeder);
    est.flush();
    const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();

    lpvimo::write_trajectory(out_dir + "/trajectory.tum", trajectory,
                             lpvimo::TrajectoryFormat::kTum);
    lpvimo::PoseTrajectory keyframes;
    keyframes.name = "keyframes";
    for (const auto& k : est.keyframes()) keyframes.push_back(k.t_ns, k.T_w_b);
    lpvimo::write_trajectory(out_dir + "/keyframes.tum", keyframes, lpvimo::TrajectoryFormat::kTum);
    lpvimo::LidarScan map;
    for (const auto& p : est.map_points())
      map.points.push_back({p.x(), p.y(), p.z(), 0.0f, 0, 0.0f});
    lpvimo::write_pcd(out_dir + "/map.pcd", map);

    // The global pose graph over the whole run (config pose_graph): a smoothed copy of every
    // state, written next to the online trajectory.
    std::string graph_summary;
    if (config.pose_graph.enabled && est.initialized()) {
      const auto tg = Clock::now();
      const lpvimo::SmoothedTrajectory smoothed = est.smoothed_trajectory();
      const double graph_s = std::chrono::duration<double>(Clock::now() - tg).count();
      lpvimo::PoseTrajectory out;
      out.name = "lpvimo smoothed";
      for (const auto& n : smoothed.poses) out.push_back(n.t_ns, n.T_w_b);
      lpvimo::write_trajectory(out_dir + "/trajectory_smoothed.tum", out,
                               lpvimo::TrajectoryFormat::kTum);
      const lpvimo::PoseGraphReport& g = smoothed.report;
      std::ostringstream os;
      os << "pose graph: " << g.nodes << " nodes, " << g.relative_factors << " relative, "
         << g.height_factors << " height factors (" << g.unmatched_heights << " unmatched, "
         << g.sloped_heights << " on sloped ground), " << g.levels << " ground levels; "
         << g.iterations << " iterations" << (g.converged ? " (converged)" : " (not converged)")
         << ", cost " << g.initial_cost << " -> " << g.final_cost << ", " << graph_s << " s\n";
      graph_summary = os.str();
    } else {
      // A smoothed trajectory of an earlier run into the same folder would pass for this one's.
      std::filesystem::remove(out_dir + "/trajectory_smoothed.tum");
    }

    std::ostringstream summary;
    summary << "dataset: " << dataset << "\nconfig: " << config_path << '\n';
    for (const std::string& o : overrides) summary << "override: " << o << '\n';
    summary << "scans processed: " << scan_ms.size() << ", keyframes: " << keyframes.size()
            << ", map points: " << map.points.size() << '\n'
            << "data duration: " << feeder.data_duration_s() << " s, wall time: " << wall_s
            << " s, real-time factor: " << (wall_s > 0 ? feeder.data_duration_s() / wall_s : 0.0)
            << '\n'
            << "per-scan pipeline: median " << median(scan_ms) << " ms\n"
            << graph_summary << gravity_note << feeder.unreadable_summary()
            << lpvimo::run::health_summary(est.health());
    std::cout << summary.str();
    std::ofstream(out_dir + "/summary.txt") << summary.str();
    if (!est.health().initialized) {
      std::cerr << "lpvimo_run: the estimator never initialized: " << est.health().init_report
                << '\n';
      return 2;
    }
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::cerr << "lpvimo_run: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

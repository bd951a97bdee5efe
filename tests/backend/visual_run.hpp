// Test support for the Estimator with the camera: the simulator's messages kept in memory, and
// one run of configs/vio.yaml over them.
#pragma once

#include <functional>
#include <vector>

#include "estimator_harness.hpp"
#include "lpvimo/sim/scene_simulator.hpp"

namespace lpvimo::test {

inline SimulationConfig camera_imu_only(double duration_s) {
  SimulationConfig cfg = SimulationConfig::defaults();
  cfg.seed = 1;
  cfg.duration_s = duration_s;
  cfg.lidar = cfg.mag = cfg.flow = false;
  return cfg;
}

// The simulator's messages kept in memory, so that two configurations see the same data
// without rendering the camera twice.
class Recording : public DatasetConsumer {
 public:
  void on_imu(const ImuSample& s) override { add(s, &DatasetConsumer::on_imu); }
  void on_camera(const CameraFrame& f) override { add(f, &DatasetConsumer::on_camera); }
  void on_ground_truth(const GroundTruthSample& g) override {
    add(g, &DatasetConsumer::on_ground_truth);
  }
  void replay(DatasetConsumer& c) const {
    for (const auto& e : events_) e(c);
  }

 private:
  template <typename M>
  void add(const M& m, void (DatasetConsumer::*f)(const M&)) {
    events_.push_back([m, f](DatasetConsumer& c) { (c.*f)(m); });
  }
  std::vector<std::function<void(DatasetConsumer&)>> events_;
};

struct VisualRun {
  double rmse_m = 0.0, path_m = 0.0;
  Health health;
  double rotation_rmse_rad = 0.0;
};

/// configs/vio.yaml, with the camera or without, and with `edit` applied to the config.
inline VisualRun run(const Recording& data, const DatasetCalib& calib, bool use_camera,
                     const std::function<void(EstimatorConfig&)>& edit = {}) {
  EstimatorConfig cfg = EstimatorConfig::load_file("configs/vio.yaml");
  cfg.use_camera = use_camera;
  if (edit) edit(cfg);
  Estimator est(cfg, calib);
  Harness h(est, calib);
  data.replay(h);
  est.flush();
  return {h.first_pose_aligned_rmse(), h.truth_path_length_m(), est.health(),
          h.first_pose_aligned_rotation_rmse_rad()};
}

}  // namespace lpvimo::test

// Test support for the Estimator: streams the simulator into it and compares with the truth.
#pragma once

#include <cmath>
#include <cstdlib>
#include <vector>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/io/dataset.hpp"

namespace lpvimo::test {

// Streams the simulator into the estimator (no disk) and records the estimate at every scan
// next to the ground truth at the same stamp. Tests that alter one stream derive from it.
class Harness : public DatasetConsumer {
 public:
  Harness(Estimator& est, const DatasetCalib& calib) : est_(est), calib_(calib) {
    est_.set_update_callback([this](const StateUpdate& r) { results.push_back(r); });
  }
  void on_imu(const ImuSample& s) override { est_.add_imu(s); }
  void on_lidar(const LidarScan& s) override { est_.add_lidar_scan(s); }
  void on_mag(const MagSample& m) override { est_.add_magnetometer(m); }
  void on_flow(const FlowSample& f) override { est_.add_optical_flow(f); }
  void on_range(const RangeSample& r) override { est_.add_range(r); }
  void on_camera(const CameraFrame& f) override { est_.add_polarization_image(f); }
  void on_ground_truth(const GroundTruthSample& g) override { truth.push_back(g.state); }

  // The ground-truth state nearest in time to t (truth must not be empty).
  const NavState& truth_at(TimeNs t) const {
    const NavState* best = &truth.front();
    for (const auto& s : truth) {
      if (std::llabs(s.t_ns - t) < std::llabs(best->t_ns - t)) best = &s;
    }
    return *best;
  }

  // The paper's first-pose alignment: the transform that puts the first estimated pose on the
  // ground truth at its stamp.
  SE3 first_pose_alignment() const {
    return truth_at(results.front().t_ns).T_w_b() * results.front().T_w_b.inverse();
  }

  // Position error after the first-pose alignment: RMSE over all scans [m].
  double first_pose_aligned_rmse() const {
    const SE3 align = first_pose_alignment();
    double sum = 0.0;
    for (const auto& r : results) {
      sum += ((align * r.T_w_b).translation() - truth_at(r.t_ns).p_w_b).squaredNorm();
    }
    return std::sqrt(sum / results.size());
  }

  // The same alignment's attitude error: RMSE over all states of ‖Log(R_trueᵀ·R_est)‖ [rad].
  double first_pose_aligned_rotation_rmse_rad() const {
    const SE3 align = first_pose_alignment();
    double sum = 0.0;
    for (const auto& r : results) {
      const Eigen::Matrix3d R_err =
          truth_at(r.t_ns).T_w_b().rotation().transpose() * (align * r.T_w_b).rotation();
      sum += so3_log(R_err).squaredNorm();
    }
    return std::sqrt(sum / results.size());
  }

  double truth_path_length_m() const {
    double length = 0.0;
    for (std::size_t i = 1; i < truth.size(); ++i) {
      length += (truth[i].p_w_b - truth[i - 1].p_w_b).norm();
    }
    return length;
  }

  std::vector<StateUpdate> results;
  std::vector<NavState> truth;

 private:
  Estimator& est_;
  DatasetCalib calib_;
};

inline EstimatorConfig lio_config() { return EstimatorConfig::load_file("configs/lio.yaml"); }

/// The sum of a sensor's counters: every message received ends in exactly one of them.
inline std::uint64_t accounted(const SensorHealth& h) { return h.accounted(); }

/// The harness with no IMU sample in [start_s, end_s): an IMU outage.
class ImuOutage : public Harness {
 public:
  ImuOutage(Estimator& est, const DatasetCalib& calib, double start_s, double end_s)
      : Harness(est, calib), start_ns_(s_to_ns(start_s)), end_ns_(s_to_ns(end_s)) {}
  void on_imu(const ImuSample& s) override {
    if (s.t_ns < start_ns_ || s.t_ns >= end_ns_) Harness::on_imu(s);
  }

 private:
  TimeNs start_ns_, end_ns_;
};

/// One IMU outage cost one restart, every scan is accounted for, and the run ends within
/// 0.1 m/s of the true velocity.
inline void expect_one_restart_for_the_outage(const Health& h, const Harness& feed) {
  EXPECT_EQ(h.imu_gaps, 1u);
  EXPECT_EQ(h.reinitializations, 1u) << h.last_event;
  EXPECT_EQ(h.lidar.received, accounted(h.lidar));
  ASSERT_FALSE(feed.results.empty());
  const StateUpdate& last = feed.results.back();
  EXPECT_LT((last.state.v_w - feed.truth_at(last.t_ns).v_w).norm(), 0.1);
}

}  // namespace lpvimo::test

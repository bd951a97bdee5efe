// The Estimator's aiding sensors: magnetometer heading, optical-flow velocity and range height
// factors on the window states (models, gates and residuals in lpvimo/aiding/, derivations in
// docs/factors.md). Each aiding message is attached to the window state nearest in time.
#pragma once

#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include "lpvimo/aiding/acc_fault_monitor.hpp"
#include "lpvimo/aiding/flow_gate.hpp"
#include "lpvimo/aiding/flow_model.hpp"
#include "lpvimo/aiding/frame_period_check.hpp"
#include "lpvimo/aiding/ground_level_tracker.hpp"
#include "lpvimo/aiding/magnetometer_gate.hpp"
#include "lpvimo/aiding/magnetometer_model.hpp"
#include "lpvimo/aiding/range_height.hpp"
#include "lpvimo/backend/estimator_config.hpp"
#include "lpvimo/backend/health.hpp"
#include "lpvimo/backend/pose_graph.hpp"
#include "lpvimo/backend/sliding_window.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/io/dataset.hpp"
#include "lpvimo/io/dataset_calib.hpp"

namespace ceres {
class LossFunction;
}

namespace lpvimo {

/// The aiding messages attached to one new state.
struct AidingBatch {
  std::vector<MagSample> mag;
  std::vector<FlowSample> flow;
  std::vector<RangeSample> range;
};

class AidingFusion {
 public:
  /// Throws ConfigError when an enabled sensor has no calibration.
  AidingFusion(const EstimatorConfig& config, const DatasetCalib& calib);

  bool uses_magnetometer() const { return mag_.has_value(); }
  bool uses_flow() const { return flow_.has_value(); }
  bool uses_range() const { return range_.has_value(); }
  bool estimates_flow_scale() const;
  /// The flow σ in use is the calibration's (optical_flow.noise_from_calibration), not the
  /// config's.
  bool flow_noise_from_calibration() const { return flow_noise_from_calibration_; }

  /// Completes the initial state: ENU yaw from the magnetometer readings of the static window
  /// (when configured) and the flow view axis (the sensor ±z pointing down at `s0`'s attitude).
  /// Returns the yaw σ of the initial prior [rad] when the magnetometer set the yaw.
  std::optional<double> initialize(NavState& s0, const std::vector<MagSample>& static_window);

  /// Adds the factors of `batch` to the window: on `state` (just pushed, at `predicted`), and
  /// the flow-scale random walk from `prev`. `imu` covers the batch's stamps (gyro rate).
  /// `P_v_pred` [m²/s², world] is the predicted velocity's covariance, for the accelerometer
  /// fault test (docs/factors.md §6.4).
  void add_factors(SlidingWindow& window, WindowState& prev, WindowState& state,
                   const NavState& predicted, const Eigen::Matrix3d& P_v_pred,
                   const AidingBatch& batch, const std::vector<ImuSample>& imu, Health& health);
  /// The IMU preintegration settings for the next interval: `nominal`, with the accelerometer
  /// bias random walk of accelerometer_fault while the fault is declared.
  PreintegrationParams imu_params(const PreintegrationParams& nominal) const;
  /// The prior on the first state's flow scale (when estimated).
  void add_first_state_factors(SlidingWindow& window, WindowState& state);

  /// Every height reading fused so far, for the global pose graph (kept only when
  /// pose_graph.enabled).
  const std::vector<PoseGraphHeight>& fused_heights() const { return fused_heights_; }

  /// The magnetometer decision of the last add_factors call, if a reading was evaluated (once).
  std::optional<MagnetometerDecision> take_mag_decision() {
    return std::exchange(mag_decision_, {});
  }

 private:
  void add_mag(SlidingWindow& window, WindowState& state, const NavState& predicted,
               const std::vector<MagSample>& mags, Health& health);
  void add_flow(SlidingWindow& window, WindowState& state, const NavState& predicted,
                const Eigen::Matrix3d& P_v_pred, const AidingBatch& batch,
                const std::vector<ImuSample>& imu, Health& health);
  void add_height(SlidingWindow& window, WindowState& state, const NavState& predicted,
                  const RangeBeam& beam, double range_m, TimeNs t_ns, Health& health,
                  SensorHealth* counters);  // the range sensor's, or none for the flow's height
  std::shared_ptr<ceres::LossFunction> flow_loss_, range_loss_, mag_loss_;

  EstimatorConfig cfg_;
  std::optional<MagnetometerModel> mag_;
  std::optional<MagnetometerGate> mag_gate_;
  bool heading_initialized_ = false;
  std::optional<MagnetometerDecision> mag_decision_;
  std::optional<FlowCalib> flow_;
  bool flow_noise_from_calibration_ = false;
  FlowMount flow_mount_;
  std::optional<FlowGate> flow_gate_;
  std::optional<RangeCalib> range_;
  RangeBeam range_beam_;
  std::optional<GroundLevelTracker> ground_;
  std::deque<RangeSample> recent_ranges_;  // for the distance of raw angular flow (range_at_stamp)
  std::optional<TimeNs> last_flow_t_ns_;   // for the frames dropped before a reading
  std::optional<FramePeriodCheck> frame_period_check_;  // of optical_flow.frame_period_s
  std::optional<AccelerometerFaultMonitor> acc_fault_;
  std::vector<PoseGraphHeight> fused_heights_;
};

}  // namespace lpvimo

// lpvimo::Estimator — the single entry point: time-stamped sensor messages in, state (with
// covariance) at IMU rate, keyframe trajectory, map and per-subsystem health out.
//
//   lpvimo::Estimator est(lpvimo::EstimatorConfig::load_file("configs/lio.yaml"), calib);
//                                   // (installed: ${lpvimo_PRESETS_DIR}/lio.yaml)
//   est.add_imu(sample);          // every IMU sample, in order
//   est.add_lidar_scan(scan);     // every sweep (stamp = sweep start, sensor clock)
//   est.flush();                  // at the end of the data
//
// Synchronous: no threads of its own; every call processes what has become processable. Results
// never depend on the wall clock (it is read for the timing report only). Not thread-safe: call
// it from one thread (or under one lock). The callbacks run inside add_* / flush() on the
// calling thread; they may read the estimator (latest_state(), health(), ...) but must not
// call add_* or flush().
//
// Errors: the constructor throws ConfigError for a config or calibration that cannot work; the
// add_* calls never throw on bad data, they return a MessageStatus and count the reason in
// health() (docs/conventions.md §"Errors").
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "lpvimo/backend/estimator_config.hpp"
#include "lpvimo/backend/health.hpp"
#include "lpvimo/backend/pose_graph.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/core/se3.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/io/dataset.hpp"
#include "lpvimo/io/dataset_calib.hpp"
#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo {

/// What became of a message handed to an add_* call.
enum class MessageStatus {
  kAccepted,         ///< buffered or processed
  kRejectedInvalid,  ///< non-finite values or empty content
  kRejectedOrder,    ///< stamp not after the previous one of the same sensor
  kRejectedLate,     ///< older than what the estimator has already processed
  kIgnored,          ///< this configuration does not fuse the sensor: counted, not inspected
};

/// A state with its 15×15 covariance in [δp, δθ, δv, δb_a, δb_g].
struct StateEstimate {
  NavState state;
  Eigen::Matrix<double, 15, 15> covariance = Eigen::Matrix<double, 15, 15>::Identity();
};

/// Wall-clock stage times of one update [ms] (reporting only).
struct ScanTiming {
  double preprocess_ms = 0, deskew_ms = 0, features_ms = 0, registration_ms = 0;
  double optimization_ms = 0, marginalization_ms = 0, map_update_ms = 0, total_ms = 0;
};

/// The magnetometer gates' verdict on the reading that stood for a state (docs/factors.md §3).
struct MagnetometerDecision {
  TimeNs t_ns = 0;                ///< the reading's stamp on the IMU clock
  MagnetometerGateResult result;  ///< deviations and per-gate verdicts; fused iff accepted()
};

/// The outcome of one new window state: at a LiDAR scan's stamp, or at the state clock
/// (`state_rate_hz`) when no LiDAR is configured.
struct StateUpdate {
  TimeNs t_ns = 0;          ///< the state's stamp on the IMU clock
  NavState state;           ///< optimized state at the stamp
  SE3 T_w_b;                ///< its pose (= state.T_w_b())
  bool has_scan = false;    ///< a LiDAR scan was processed at this stamp
  bool registered = false;  ///< the scan-to-map registration succeeded
  bool degenerate = false;  ///< ... with at least one degenerate direction
  bool keyframe = false;    ///< inserted into the local map
  int solver_iterations = 0;
  ScanTiming timing;
  /// The magnetometer reading evaluated for this state, when one was.
  std::optional<MagnetometerDecision> magnetometer;
};

/// A keyframe's pose (updated while it is inside the window, fixed afterwards).
struct KeyframePose {
  TimeNs t_ns = 0;
  SE3 T_w_b;
};

class Estimator {
 public:
  /// Throws ConfigError when the config or calibration cannot work (e.g. LiDAR enabled but no
  /// LiDAR calibration).
  Estimator(EstimatorConfig config, DatasetCalib calib);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  /// One IMU sample (body frame, IMU clock).
  MessageStatus add_imu(const ImuSample& sample);
  /// One LiDAR sweep on the LiDAR clock (the calibrated time offset is applied here).
  MessageStatus add_lidar_scan(const LidarScan& scan);
  /// One magnetometer reading [µT] in the magnetometer frame, on its own clock.
  MessageStatus add_magnetometer(const MagSample& sample);
  /// One optical-flow module reading (velocity + height, or raw angular flow).
  MessageStatus add_optical_flow(const FlowSample& sample);
  /// One range (ToF) reading along the sensor's beam.
  MessageStatus add_range(const RangeSample& sample);
  /// One camera frame on the camera clock (cam0: a raw polarization mosaic, or for a gray camera
  /// the gray image, of the calibration's size, 1 channel, 8 bit). Fused with use_camera
  /// (docs/backend.md §"Visual landmarks"); a frame of the wrong size or without pixels is rejected
  /// as invalid.
  MessageStatus add_polarization_image(const CameraFrame& frame);
  /// Processes everything still buffered (end of data); what no IMU data covers is counted as
  /// unprocessed in health(). Not terminal: messages after it are taken as before.
  void flush();

  bool initialized() const;
  /// The newest state propagated to the newest IMU sample, with covariance; nullopt before
  /// initialization.
  std::optional<StateEstimate> latest_state() const;
  /// Every keyframe so far.
  std::vector<KeyframePose> keyframes() const;
  /// The global pose graph (config `pose_graph`) solved over every state so far, each as it
  /// left the window (the newest ones as they are now), with the fused height readings: one
  /// smoothed pose per state. Call after flush() for the whole run. ConfigError when
  /// pose_graph.enabled is false.
  SmoothedTrajectory smoothed_trajectory() const;
  /// The global map: all keyframes' features in the world frame, voxel-downsampled [m].
  std::vector<Eigen::Vector3f> map_points() const;
  const Health& health() const;

  /// Called after each new state (each processed scan, or each state-clock tick).
  void set_update_callback(std::function<void(const StateUpdate&)> callback);
  /// Called at every IMU sample once initialized (IMU-rate output).
  void set_imu_state_callback(std::function<void(const StateEstimate&)> callback);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lpvimo

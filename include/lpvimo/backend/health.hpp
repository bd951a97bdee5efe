// Per-subsystem health of the Estimator: what each sensor delivered, what was rejected and why,
// and the state of the estimate (OK / DEGRADED / FAILED / REINIT).
#pragma once

#include <cstdint>
#include <string>

#include "lpvimo/aiding/acc_fault_monitor.hpp"
#include "lpvimo/aiding/flow_gate.hpp"
#include "lpvimo/aiding/ground_level_tracker.hpp"
#include "lpvimo/aiding/magnetometer_gate.hpp"
#include "lpvimo/core/time.hpp"

namespace lpvimo {

enum class SubsystemStatus {
  kUnused,  ///< not configured or no data yet
  kOk,
  kDegraded,  ///< working with reduced information (e.g. degenerate LiDAR geometry)
  kFailed,    ///< its last measurement could not be used
  kReinit,    ///< the estimator restarted from the last good state
};

/// Human-readable status name ("ok", "degraded", ...).
const char* to_string(SubsystemStatus status);

/// Counters of one sensor's input stream. Every message ends in exactly one counter.
struct SensorHealth {
  SubsystemStatus status = SubsystemStatus::kUnused;
  std::uint64_t received = 0;
  std::uint64_t used = 0;              ///< processed into the estimate
  std::uint64_t rejected_invalid = 0;  ///< non-finite values, empty scans, bad sizes
  std::uint64_t rejected_order = 0;    ///< stamp going back or duplicate within this sensor
  std::uint64_t rejected_late = 0;     ///< older than the estimator's processed horizon
  std::uint64_t pending = 0;           ///< buffered, waiting for data to cover it
  std::uint64_t skipped = 0;           ///< before initialisation, or lost to a restart
  std::uint64_t gated = 0;             ///< not fused: judged by a gate or the ground tracker
  std::uint64_t unprocessed = 0;       ///< left over at flush() (no IMU data covered it)
  std::uint64_t ignored = 0;     ///< not fused: the sensor is off (in the config, or for this run)
  std::uint64_t superseded = 0;  ///< not fused: a reading nearer the state stood for it
  std::string last_error;        ///< why the last message was rejected

  /// The sum of the counters after `received`: equal to it when every message is accounted for.
  std::uint64_t accounted() const;
};

/// LiDAR front-end statistics.
struct LidarHealth {
  std::uint64_t registrations_ok = 0;
  std::uint64_t registrations_failed = 0;
  std::uint64_t degenerate_scans = 0;    ///< registrations with ≥ 1 degenerate direction
  std::uint64_t points_dropped = 0;      ///< non-finite, at the origin, out of range, bad ring
  std::uint64_t scans_without_time = 0;  ///< not deskewed (no per-point time)
  int last_num_degenerate = 0;           ///< degenerate directions of the last registration
  double last_min_normalized_eigenvalue = 0.0;
  std::string last_message;
};

/// The visual front end and its landmarks (docs/backend.md §"Visual landmarks").
struct VisionHealth {
  std::uint64_t frames_tracked = 0;     ///< camera frames through the feature tracker
  std::uint64_t frames_unattached = 0;  ///< no window state within max_frame_offset_s
  int last_features = 0;                ///< features of the last tracked frame
  int last_tracked_from_previous = 0;   ///< of them, followed from the frame before
  std::uint64_t observations = 0;       ///< feature observations attached to window states
  std::uint64_t landmarks_created = 0;
  std::uint64_t triangulation_failed = 0;        ///< attempts on tracks long enough that failed:
  std::uint64_t triangulation_low_parallax = 0;  ///< ... of them for too little parallax
  std::uint64_t triangulation_large_error = 0;   ///< ... for a view's error above the limit
  std::uint64_t landmarks_outliers = 0;          ///< removed after a solve (residual, depth)
  std::uint64_t landmarks_marginalized = 0;      ///< into the prior with their anchor state
  std::uint64_t landmarks_dropped = 0;           ///< left with their anchor, too little parallax
  std::uint64_t factors_added = 0;               ///< reprojection factors
  std::uint64_t landmark_cap_reached = 0;        ///< tracks not made landmarks: max_landmarks
  std::uint64_t zero_velocity_updates = 0;       ///< states held at rest by a still image
  int active_landmarks = 0;                      ///< in the window now
  /// Stretches of at least camera.blind_after_s with no landmark in the window and no
  /// zero-velocity update (the camera then constrains nothing), and their total length [s].
  std::uint64_t blind_episodes = 0;
  double blind_s = 0.0;
  /// The velocity check (camera.velocity_check): estimates made, and corrections applied.
  std::uint64_t velocity_checks = 0;
  std::uint64_t velocity_corrections = 0;
  double last_velocity_correction_mps = 0.0;  ///< |δv| of the last one applied
};

struct Health {
  SubsystemStatus estimator = SubsystemStatus::kUnused;
  bool initialized = false;
  std::string init_report;  ///< the static-initialisation checks (last attempt)
  std::uint64_t init_attempts = 0;
  std::uint64_t reinitializations = 0;
  std::string last_event;     ///< the last notable event (reinit reason, solver message)
  TimeNs last_update_ns = 0;  ///< stamp of the newest optimized state
  SensorHealth imu;
  SensorHealth lidar;
  std::uint64_t imu_gaps = 0;  ///< gaps longer than imu.max_sample_gap_s
  LidarHealth lidar_frontend;
  SensorHealth mag;
  SensorHealth flow;
  SensorHealth range;
  SensorHealth camera;
  VisionHealth vision;
  MagnetometerGateCounts mag_gates;             ///< norm / dip / heading gates (docs/factors.md)
  FlowGateCounts flow_gates;                    ///< quality / magnitude / distance / tilt gates
  std::uint64_t flow_after_dropped_frames = 0;  ///< readings rescaled for frames missed before
  /// optical_flow.frame_period_s does not fit the readings (none as close as 1.5 periods among
  /// the first 50 gaps): the rescaling was switched off (aiding/frame_period_check.hpp).
  bool flow_frame_period_mismatch = false;
  bool flow_noise_from_calibration = false;  ///< the flow σ is flow0's, not the config's
  GroundLevelCounts ground;                  ///< height readings fused, held, ground-level changes
  AccFaultCounts acc_fault;                  ///< IMU-vs-flow consistency test (accelerometer fault)
  bool acc_fault_active = false;             ///< the accelerometer fault is declared now
  double acc_fault_statistic = 0.0;  ///< the test's T at the newest tested state (χ²(2) under H0)
  /// Non-holonomic constraints added (when `non_holonomic.enabled`: one per window state after
  /// the first or a restart one).
  std::uint64_t non_holonomic_constraints = 0;
};

}  // namespace lpvimo

// Settings of the Estimator: plain structs with defaults and units, loaded from YAML
// (configs/*.yaml; every key documented in docs/configuration.md).
#pragma once

#include <string>
#include <vector>

#include "lpvimo/aiding/acc_fault_monitor.hpp"
#include "lpvimo/aiding/aiding_config.hpp"
#include "lpvimo/aiding/non_holonomic_factor.hpp"
#include "lpvimo/backend/pose_graph.hpp"
#include "lpvimo/backend/sliding_window.hpp"
#include "lpvimo/backend/visual_config.hpp"
#include "lpvimo/imu/preintegration.hpp"
#include "lpvimo/imu/static_init.hpp"
#include "lpvimo/lidar/feature_extractor.hpp"
#include "lpvimo/lidar/local_map.hpp"
#include "lpvimo/lidar/scan_preprocess.hpp"
#include "lpvimo/lidar/scan_registration.hpp"

namespace lpvimo {

class ConfigReader;

/// Standard deviations of the prior on the first state (the gauge) and after a reinit.
struct InitialPriorConfig {
  double position_sigma_m = 1e-3;    ///< origin of the world frame
  double yaw_sigma_rad = 1e-3;       ///< world yaw = first body yaw (no heading source)
  double tilt_sigma_rad = 0.02;      ///< roll/pitch from static initialisation
  double velocity_sigma_mps = 0.05;  ///< static start: v ≈ 0
  double acc_bias_sigma_mps2 = 0.1;  ///< accelerometer bias is not observable at rest
  /// A-priori gyroscope bias spread (turn-on bias, or what a firmware calibration leaves).
  double gyro_bias_sigma_radps = 5e-3;
  /// After a static start, fuse this prior with the window's mean rate and its standard error
  /// (gyro_bias_after_window) instead of centring gyro_bias_sigma_radps on the mean rate.
  bool gyro_bias_from_window = false;
  /// After a static start, centre the accelerometer-bias prior on its component along gravity,
  /// (|ā| − g)·â with ā the window's mean specific force (at rest |f| = g, so that component is
  /// observable; the horizontal ones are not, a tilt explains them). Without it the prior is
  /// centred on zero, and a sensor without a vertical reference (VIO) takes the difference as
  /// a vertical acceleration.
  bool acc_bias_from_window = false;
  /// Inflation of the sigmas above when restarting from the last good state after divergence.
  double reinit_inflation = 10.0;
  static InitialPriorConfig load(const ConfigReader& reader);
};

/// When the solution counts as diverged (then the estimator reinitialises).
struct DivergenceConfig {
  double max_speed_mps = 30.0;       ///< |v_w| above this is divergence
  double max_acc_bias_mps2 = 2.0;    ///< |b_a| above this
  double max_gyro_bias_radps = 0.2;  ///< |b_g| above this
  static DivergenceConfig load(const ConfigReader& reader);
};

/// The smoother.
struct WindowConfig {
  int size = 10;                   ///< states kept (older ones are marginalized)
  int max_iterations = 10;         ///< Ceres iterations per scan (effort bound)
  double keyframe_time_s = 5.0;    ///< a keyframe at least this often even when still [s]
  double lidar_huber_scale = 3.5;  ///< Huber scale of the whitened LiDAR pose factor
  static WindowConfig load(const ConfigReader& reader);
};

/// Everything of the LiDAR front end the estimator runs per scan.
struct LidarFrontendConfig {
  ScanPreprocessConfig preprocess;
  FeatureConfig features;
  LocalMapConfig map;
  RegistrationConfig registration;
  int deskew_knots = 10;            ///< IMU-propagated poses per sweep for deskew interpolation
  double sweep_duration_s = 0.1;    ///< used when a scan has no per-point time [s]
  double global_map_voxel_m = 0.4;  ///< leaf of the map returned by Estimator::map_points() [m]
  /// Register with the IMU prediction and its covariance as a prior (MAP registration, degenerate
  /// directions left to the prior) instead of LiDAR-only with solution remapping. Off: measured
  /// worse on the simulated scenes (docs/results.md).
  bool use_prediction_prior = false;
  /// After an IMU outage the first scan is registered from a constant-velocity guess that is
  /// off by ½·a·Δt² (3 m for 0.5 m/s² over 3.5 s): its registrations start with a neighbour
  /// gate this wide, and take registration.max_iterations + 20 iterations (docs/backend.md) [m].
  double outage_search_radius_m = 3.0;
  /// Scans are kept through an IMU outage for up to this long after the last IMU sample (while
  /// the LiDAR stream goes on: each is held until the next one follows it), to track the body
  /// through it with the LiDAR alone; beyond it they are rejected as stamped too far ahead
  /// (max_stamp_lead_s, which alone bounds the track at 0). 10 s of 10 Hz scans of 30 000
  /// points hold about 70 MB; at most 20 [s].
  double outage_track_max_s = 10.0;
  static LidarFrontendConfig load(const ConfigReader& reader);
};

struct EstimatorConfig {
  PreintegrationParams imu;
  /// Factor on the calibration's IMU noise densities (used instead of imu.* noise keys when the
  /// calibration has them).
  double imu_noise_scale = 1.0;
  /// Extra factor on the accelerometer white-noise density alone (after imu_noise_scale):
  /// rotor vibration raises the accelerometer's in-flight noise far more than the gyro's.
  double acc_noise_scale = 1.0;
  StaticInitParams static_init;
  double static_window_s = 1.0;  ///< IMU history used for static initialisation [s]
  /// Initialise also from a start that is not static (tilt from the mean specific force, zero
  /// gyro bias) instead of waiting for a still moment; for platforms that never stand still.
  bool allow_moving_start = false;
  InitialPriorConfig initial_prior;
  DivergenceConfig divergence;
  WindowConfig window;
  bool use_lidar = true;
  LidarFrontendConfig lidar;
  /// Without LiDAR, window states are created at this rate [Hz] (with LiDAR: one per scan).
  double state_rate_hz = 20.0;
  /// Aiding sensors (docs/factors.md); each needs its calibration in the dataset.
  bool use_magnetometer = false;  ///< heading factors; the world frame becomes ENU
  MagnetometerAidingConfig magnetometer;
  bool use_flow = false;  ///< optical-flow velocity factors
  FlowAidingConfig flow;
  bool use_range = false;  ///< range (ToF) height factors
  RangeAidingConfig range;
  /// The camera (cam0): feature tracks as landmarks with reprojection factors (section
  /// `camera`, docs/backend.md §"Visual landmarks").
  bool use_camera = false;
  VisualConfig camera;
  /// IMU-vs-flow consistency test and the response to an accelerometer fault (section
  /// `accelerometer_fault`, docs/factors.md §6.4); needs use_flow.
  AccFaultConfig acc_fault;
  /// The global pose graph over all window states (section `pose_graph`,
  /// backend/pose_graph.hpp): Estimator::smoothed_trajectory().
  PoseGraphConfig pose_graph;
  /// The non-holonomic constraint of a wheeled vehicle (section `non_holonomic`,
  /// aiding/non_holonomic_factor.hpp): off unless enabled.
  NonHolonomicConfig non_holonomic;
  /// Messages of different sensors may arrive out of order by up to this much [s].
  double reorder_tolerance_s = 0.05;
  /// A LiDAR, camera or aiding message stamped more than this ahead of the newest IMU sample
  /// is rejected as invalid: the IMU is the estimator's clock [s].
  double max_stamp_lead_s = 1.0;
  /// IMU history kept behind the newest IMU sample [s].
  double imu_buffer_s = 5.0;

  /// Checks the values the estimator's structure depends on (window size and iterations, state
  /// rate, static window, IMU buffer, stamp tolerances): ConfigError naming the key. load() and
  /// the Estimator's constructor call it, so a config built in code is checked as a file is.
  void validate() const;
  /// Reads a whole config file (the top-level keys and the sections imu, static_init,
  /// initial_prior, divergence, window, lidar, magnetometer, camera, optical_flow, range,
  /// accelerometer_fault, pose_graph; docs/configuration.md), rejects unknown and repeated keys.
  static EstimatorConfig load(const ConfigReader& root);
  /// The file with `overrides` ("a.b=VALUE" each, ConfigReader::set) applied before reading.
  static EstimatorConfig load_file(const std::string& path,
                                   const std::vector<std::string>& overrides = {});
};

}  // namespace lpvimo

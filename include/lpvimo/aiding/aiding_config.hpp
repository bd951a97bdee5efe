// The aiding sections of an estimator config (configs/liomo.yaml, configs/imu_flow.yaml); every
// key, unit and default is listed in docs/factors.md §9. Each struct loads from its own section,
// so the estimator config nests them: `magnetometer:`, `optical_flow:`, `range:`.
#pragma once

#include "lpvimo/aiding/flow_gate.hpp"
#include "lpvimo/aiding/ground_level_tracker.hpp"
#include "lpvimo/aiding/magnetometer_gate.hpp"
#include "lpvimo/aiding/robust_loss.hpp"

namespace lpvimo {

class ConfigReader;

struct MagnetometerAidingConfig {
  bool enabled = true;
  double heading_noise_deg = 3.0;  ///< σ₀ of the heading factor [deg]
  /// κ of disturbed_heading_sigma: σ_ψ grows with the disturbance the gates measured (0 = off)
  double disturbance_inflation = 1.0;
  double static_window_s = 1.0;  ///< window averaged for the initial heading [s]
  MagnetometerGateConfig gate;   ///< section `gate`
  RobustLossConfig loss;         ///< section `loss`
  static MagnetometerAidingConfig load(const ConfigReader& section);
};

struct FlowAidingConfig {
  bool enabled = true;
  double angular_noise_radps = 0.45;       ///< σ of raw angular flow per axis [rad/s]
  double velocity_noise_mps_per_m = 0.05;  ///< σ of module velocity per metre of height [m/s/m]
  double min_velocity_noise_mps = 0.02;    ///< floor of that σ [m/s]
  /// angular_noise_radps / velocity_noise_mps_per_m from flow0's calibration where it states
  /// them (> 0); the floor stays.
  bool noise_from_calibration = true;
  bool distance_from_state = false;  ///< angular mode: d from the state height (else the range)
  bool estimate_scale = false;       ///< add a flow-scale block per state
  double initial_scale = 1.0;        ///< prior mean of the scale
  double scale_prior_sigma = 0.2;    ///< prior σ of the scale on the first block
  double scale_random_walk_per_sqrt_s = 0.02;  ///< scale random walk [1/√s]
  /// The sensor's frame period [s]; > 0 rescales a reading that follows dropped frames
  /// (flow_dropped_frames.hpp), 0 takes every reading as one frame.
  double frame_period_s = 0.0;
  int max_dropped_frames = 5;  ///< a longer gap [frames] is an outage: its reading is one frame
  FlowGateConfig gate;         ///< section `gate`
  RobustLossConfig loss;       ///< section `loss`
  static FlowAidingConfig load(const ConfigReader& section);
};

struct RangeAidingConfig {
  bool enabled = true;
  double noise_m = 0.03;  ///< σ of the height residual [m]
  double offset_m =
      0.0;  ///< added to every reading (ToF bias; Crazyflie +0.037 m: it reads short) [m]
  double min_range_m = 0.05;   ///< readings below are rejected [m]
  double max_range_m = 4.0;    ///< readings above are rejected [m]
  double max_tilt_deg = 35.0;  ///< beam further than this from down: rejected [deg]
  GroundLevelConfig ground;    ///< section `ground`
  RobustLossConfig loss;       ///< section `loss`
  static RangeAidingConfig load(const ConfigReader& section);
};

}  // namespace lpvimo

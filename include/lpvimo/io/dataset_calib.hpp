// The calibration of a dataset folder: per-sensor extrinsic T_b_s, time offset, rate and noise.
// Schema of calib.yaml in docs/dataset-format.md; also filled from EuRoC sensor.yaml files and
// from the Crazyflie (UTIL) calib.yaml.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lpvimo/core/se3.hpp"

namespace lpvimo {

class ConfigReader;

/// What every sensor has.
struct SensorCalib {
  SE3 T_b_s;                   ///< sensor frame s into the body (IMU) frame b
  double time_offset_s = 0.0;  ///< t_imu = t_sensor + time_offset_s [s]
  double rate_hz = 0.0;        ///< nominal rate [Hz]
};

struct ImuCalib {
  SensorCalib base;
  double gyroscope_noise_density = 0.0;      ///< [rad/s/√Hz]
  double gyroscope_random_walk = 0.0;        ///< [rad/s²/√Hz]
  double accelerometer_noise_density = 0.0;  ///< [m/s²/√Hz]
  double accelerometer_random_walk = 0.0;    ///< [m/s³/√Hz]
};

struct CameraCalib {
  SensorCalib base;
  int width = 0, height = 0;              ///< image size [px]
  std::array<double, 4> intrinsics{};     ///< fx, fy, cx, cy [px]
  std::string distortion_model = "none";  ///< "none" or "radial-tangential"
  std::vector<double> distortion;         ///< k1 k2 p1 p2 for radial-tangential
  bool polarization_mosaic = false;       ///< raw 2×2 polarizer mosaic (else gray)
  std::array<double, 4> polarizer_pattern_deg{90, 45, 135, 0};  ///< row-major top-left 2×2
  double exposure_s = 0.0;                                      ///< exposure time [s] (0 = unknown)
};

struct LidarCalib {
  SensorCalib base;
  int rings = 16;                    ///< number of beams
  double min_elevation_deg = -15.0;  ///< lowest beam elevation [deg]
  double max_elevation_deg = 15.0;   ///< highest beam elevation [deg]
  double azimuth_step_deg = 0.2;     ///< horizontal resolution [deg]
  double range_noise_m = 0.0;        ///< range noise std [m]
  double max_range_m = 100.0;        ///< returns beyond are missed [m]
};

struct MagCalib {
  SensorCalib base;
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();   ///< additive offset [µT]
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  ///< m = S·B + h
  double noise_uT = 0.0;                                    ///< white noise std per axis [µT]
  double field_uT = 0.0;                                    ///< Earth field magnitude [µT]
  double declination_deg = 0.0;                             ///< east of north [deg]
  double inclination_deg = 0.0;                             ///< dip below horizontal [deg]
};

/// A noise of 0 is "not stated": the estimator then takes its config's value.
struct FlowCalib {
  SensorCalib base;
  bool angular = false;              ///< raw angular flow (with range0) instead of v + height
  bool measurement_stated = false;   ///< calib.yaml named the kind; else flow0/data.csv decides
  double velocity_noise_mps = 0.0;   ///< velocity noise std at 1 m height [m/s]; grows ∝ height
  double height_noise_m = 0.0;       ///< height noise std [m] at 1 m; grows ∝ height
  double angular_noise_radps = 0.0;  ///< angular mode: flow noise std per axis [rad/s]
  int min_quality = 0;               ///< samples below are dropped by the module
};

struct RangeCalib {
  SensorCalib base;
  Eigen::Vector3d direction_s{0, 0, -1};  ///< beam direction in the sensor frame
  double noise_m = 0.0;                   ///< range noise std [m]
};

/// Everything calib.yaml (or the per-sensor sensor.yaml files) says.
struct DatasetCalib {
  std::string format = "lpvimo-dataset-1";
  double gravity_mps2 = 9.81;
  std::optional<ImuCalib> imu;
  std::optional<CameraCalib> cam;
  std::optional<LidarCalib> lidar;
  std::optional<MagCalib> mag;
  std::optional<FlowCalib> flow;
  std::optional<RangeCalib> range;
  std::optional<SensorCalib> ground_truth;
  std::string notes;  ///< free text (e.g. the simulator's scene and seed)

  /// Reads an lpvimo or Crazyflie-style calib.yaml (top-level `sensors:` map). Files declaring
  /// `format: lpvimo-dataset-1` are strict (unknown keys and a `type` other than the sensor's
  /// are a ConfigError); others are lenient. The body frame is the IMU's and its clock the
  /// reference: imu0's T_B_S must be the identity and imu0's and the ground truth's
  /// time_offset_s zero.
  static DatasetCalib load(const ConfigReader& root);
  /// The YAML text of this calibration in the lpvimo schema (load() reads it back).
  std::string to_yaml() const;
};

}  // namespace lpvimo

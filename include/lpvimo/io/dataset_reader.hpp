// Reads a dataset folder (docs/dataset-format.md): lpvimo's own layout, the EuRoC/ASL layout
// with a mav0/ level and per-sensor sensor.yaml, and the Crazyflie (UTIL) flights.
#pragma once

#include <string>
#include <vector>

#include "lpvimo/io/dataset.hpp"
#include "lpvimo/io/dataset_calib.hpp"

namespace lpvimo {

class DatasetReader {
 public:
  /// Opens `root` (the folder with the sensor folders, or its parent holding mav0/). CSV files
  /// are read at once; LiDAR scans and camera frames on demand. Throws InputError / ConfigError.
  explicit DatasetReader(const std::string& root);

  /// The folder holding imu0/, cam0/, … (root or root/mav0).
  const std::string& sensor_root() const { return sensor_root_; }
  const DatasetCalib& calib() const { return calib_; }

  const std::vector<ImuSample>& imu() const { return imu_; }
  const std::vector<MagSample>& mag() const { return mag_; }
  const std::vector<FlowSample>& flow() const { return flow_; }
  const std::vector<RangeSample>& range() const { return range_; }
  const std::vector<GroundTruthSample>& ground_truth() const { return ground_truth_; }

  /// Stamps [ns, sensor clock] of the LiDAR scans / camera frames, in file order.
  const std::vector<TimeNs>& lidar_stamps() const { return lidar_stamps_; }
  const std::vector<TimeNs>& camera_stamps() const { return camera_stamps_; }
  /// Loads scan / frame i from disk.
  LidarScan lidar(std::size_t i) const;
  CameraFrame camera(std::size_t i) const;

  /// Feeds every message to `consumer` in order of IMU-clock time (stamp + time_offset_s;
  /// a LiDAR scan at its sweep end, stamp + 1/rate), ties in the order imu, gt, mag, flow,
  /// range, lidar, camera. Stamps are passed on unchanged (sensor clock).
  void replay(DatasetConsumer& consumer) const;

 private:
  std::string sensor_root_;
  DatasetCalib calib_;
  std::vector<ImuSample> imu_;
  std::vector<MagSample> mag_;
  std::vector<FlowSample> flow_;
  std::vector<RangeSample> range_;
  std::vector<GroundTruthSample> ground_truth_;
  std::vector<TimeNs> lidar_stamps_, camera_stamps_;
  std::vector<std::string> lidar_files_, camera_files_;
};

}  // namespace lpvimo

// Writes a dataset folder (docs/dataset-format.md) from a stream of messages: a DatasetConsumer
// whose callbacks append CSV rows and write PCD scans / PNG frames.
#pragma once

#include <cstddef>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "lpvimo/io/dataset.hpp"
#include "lpvimo/io/dataset_calib.hpp"

namespace lpvimo {

class DatasetWriter : public DatasetConsumer {
 public:
  /// Creates `root` (and parents). Only sensors that receive a message get a folder.
  DatasetWriter(const std::string& root, DatasetCalib calib);
  ~DatasetWriter() override;

  void on_imu(const ImuSample& s) override;
  void on_mag(const MagSample& s) override;
  void on_flow(const FlowSample& s) override;
  void on_range(const RangeSample& s) override;
  void on_lidar(const LidarScan& scan) override;
  void on_camera(const CameraFrame& frame) override;
  void on_ground_truth(const GroundTruthSample& s) override;

  /// Flushes the CSV files and writes calib.yaml; called by the destructor if not before.
  void finish();
  /// Messages written per sensor folder name.
  const std::map<std::string, std::size_t>& counts() const { return counts_; }

 private:
  std::ofstream& csv(const std::string& sensor, const std::string& header);
  std::string root_;
  DatasetCalib calib_;
  std::map<std::string, std::unique_ptr<std::ofstream>> files_;
  std::map<std::string, std::size_t> counts_;
  bool finished_ = false;
};

}  // namespace lpvimo

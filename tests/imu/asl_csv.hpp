// Minimal test-local readers for the ASL-layout CSVs of the real-data tests (the dataset
// readers of io/ are written elsewhere). Malformed lines throw InputError naming file and line.
#pragma once

#include <string>
#include <vector>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo::test {

/// `imu0/data.csv`: t_ns, gyro x y z [rad/s], acc x y z [m/s²].
std::vector<ImuSample> read_asl_imu(const std::string& path);

/// `state_groundtruth_estimate0/data.csv`: t_ns, p (3), q (w x y z) and, when present,
/// v (3), b_g (3), b_a (3) (EuRoC vicon2gt); `has_velocity_and_biases` tells which.
std::vector<NavState> read_asl_groundtruth(const std::string& path,
                                           bool* has_velocity_and_biases = nullptr);

/// A YAML file that may start with OpenCV's "%YAML:1.0" directive (which yaml-cpp rejects).
ConfigReader read_yaml_file(const std::string& path);

}  // namespace lpvimo::test

// In-memory messages of a dataset folder (docs/dataset-format.md) and the streaming consumer
// interface that the reader's replay, the writer and the simulator share.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "lpvimo/core/image.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/core/time.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo {

/// One magnetometer reading in the magnetometer frame m.
struct MagSample {
  TimeNs t_ns = 0;                                     ///< stamp on the sensor clock [ns]
  Eigen::Vector3d field_uT = Eigen::Vector3d::Zero();  ///< measured field [µT]
};

/// One optical-flow module reading: either velocity + height or raw angular flow.
struct FlowSample {
  TimeNs t_ns = 0;            ///< stamp on the sensor clock [ns]
  bool angular = false;       ///< true: flow_x/flow_y are set; false: v_x/v_y/height are set
  double v_x_mps = 0.0;       ///< horizontal velocity along the sensor x axis [m/s]
  double v_y_mps = 0.0;       ///< horizontal velocity along the sensor y axis [m/s]
  double height_m = 0.0;      ///< distance to the ground along the sensor axis [m]
  double flow_x_radps = 0.0;  ///< angular flow about x (see calib measurement model) [rad/s]
  double flow_y_radps = 0.0;  ///< angular flow about y [rad/s]
  int quality = 255;          ///< 0 (no texture) … 255 (best)
};

/// One range (ToF) reading along the sensor's axis.
struct RangeSample {
  TimeNs t_ns = 0;       ///< stamp on the sensor clock [ns]
  double range_m = 0.0;  ///< measured distance [m]
};

/// One camera frame: a raw polarization mosaic or a gray image, 8-bit.
struct CameraFrame {
  TimeNs t_ns = 0;  ///< exposure middle on the sensor clock [ns]
  ImageU8 image;    ///< one channel, width × height of the calibration
};

/// One ground-truth state; `has_velocity_biases` is false for pose-only (8-column) files.
struct GroundTruthSample {
  NavState state;                   ///< body pose (and velocity and biases) on the IMU clock
  bool has_velocity_biases = true;  ///< whether v_w, b_a, b_g are meaningful
};

/// Receives a dataset's messages in time order on the IMU clock (docs/dataset-format.md §order).
/// Every callback defaults to doing nothing, so a consumer overrides only what it needs.
class DatasetConsumer {
 public:
  virtual ~DatasetConsumer() = default;
  virtual void on_imu(const ImuSample& /*sample*/) {}
  virtual void on_mag(const MagSample& /*sample*/) {}
  virtual void on_flow(const FlowSample& /*sample*/) {}
  virtual void on_range(const RangeSample& /*sample*/) {}
  virtual void on_lidar(const LidarScan& /*scan*/) {}
  virtual void on_camera(const CameraFrame& /*frame*/) {}
  virtual void on_ground_truth(const GroundTruthSample& /*sample*/) {}
  /// A listed scan or image file that cannot be read (missing, corrupt, wrong format):
  /// `sensor` is "lidar" or "camera", `t_ns` its stamp, `what` the reader's error. The default
  /// stops the replay with that error (an InputError); a consumer that overrides it goes on.
  virtual void on_unreadable(const std::string& sensor, TimeNs t_ns, const std::string& what);
};

}  // namespace lpvimo

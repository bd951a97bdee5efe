// One raw IMU reading: specific force and angular rate in the body (IMU) frame b.
#pragma once

#include <Eigen/Core>

#include "lpvimo/core/time.hpp"

namespace lpvimo {

/// One IMU sample on the IMU clock. acc is specific force: +g along "up" at rest.
struct ImuSample {
  TimeNs t_ns = 0;                                       ///< stamp [ns], IMU clock
  Eigen::Vector3d acc_mps2 = Eigen::Vector3d::Zero();    ///< specific force in b [m/s²]
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  ///< angular rate of b in b [rad/s]
};

/// Linear interpolation of two samples at t_ns (a.t_ns ≤ t_ns ≤ b.t_ns; a.t_ns < b.t_ns).
ImuSample interpolate(const ImuSample& a, const ImuSample& b, TimeNs t_ns);

}  // namespace lpvimo

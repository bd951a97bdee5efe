// Where the body is after an IMU outage, from the first LiDAR scan after it.
//
// Through an outage the motion is unknown: the IMU that would carry the pose across it is what
// is missing. The first scan after it is registered against the local map alone (the
// prediction is a starting point, not a prior):
// 1. Heading: a ground vehicle turns by tens of degrees in a second or two, beyond a scan
//    registration's basin, so the guess is tried at yaw offsets every 15° around the full
//    circle, nearest first; the hypothesis whose registration has the most inliers (the
//    nearest of equal ones) is kept.
// 2. Velocity: under a constant acceleration through the outage, v_end = 2·Δp/Δt − v_before,
//    with Δp from the last good state to the registered position.
// 3. Deskew: the kept hypothesis is registered once more with the sweep deskewed at that pose
//    and velocity. A sweep deskewed at a cart's old rest, 0.6 m/s too slow, put the scan 3 cm
//    short, and the window then took half the speed.
#pragma once

#include <optional>
#include <vector>

#include "lidar_frontend.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/lidar/scan_registration.hpp"

namespace lpvimo {

/// A state placed by a scan registration after an IMU outage.
struct OutagePlacement {
  RegistrationResult reg;  ///< of the final pass (its measurement is the state's LiDAR factor)
  NavState state;          ///< registered pose, velocity from the outage's Δp, biases of `guess`
};

/// Registers `scan` (stamp guess.t_ns, sweep `sweep_s`, `sweep_imu` the samples across it) as
/// above, from `guess` (pose, velocity and biases at the scan stamp) after the last good state
/// `before`. Nothing when the map is empty, when no hypothesis registers without a degenerate
/// direction, or when the velocity it implies exceeds `max_speed_mps`. Only the final pass is
/// counted into `health`.
std::optional<OutagePlacement> place_after_outage(const LidarFrontend& lidar, const LidarScan& scan,
                                                  double sweep_s,
                                                  const std::vector<ImuSample>& sweep_imu,
                                                  const NavState& guess, const NavState& before,
                                                  double max_speed_mps, LidarHealth& health);

}  // namespace lpvimo

// A scene's ground-truth path as a Trajectory: a uniform quintic B-spline in time over
// (x, y, z, yaw, pitch) whose control points follow waypoints at a speed that drops at corners,
// on the terrain height of the world, plus (hand-held rig) a walking gait: vertical bob, lateral
// sway, roll and pitch oscillations, or (multirotor) a flight: take-off, altitude and lateral
// weave and a yaw that swings about the heading, roll and pitch set by the acceleration as a
// multirotor's thrust sets them. Quintic ⇒ position C⁴, rotation C³ (C² for the multirotor,
// whose tilt follows the acceleration); the interface asks C²/C¹.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "lpvimo/sim/trajectory.hpp"
#include "lpvimo/sim/world.hpp"

namespace lpvimo {

/// How the sensors are carried.
struct RigConfig {
  enum class Kind { kCart, kHandHeld, kMultirotor };
  Kind kind = Kind::kCart;
  double speed_mps = 1.0;         ///< cruise speed [m/s]
  double corner_speed_mps = 0.4;  ///< speed at sharp corners [m/s]
  double corner_zone_m = 2.0;     ///< distance over which the speed ramps near a corner [m]
  double body_height_m = 0.9;     ///< IMU height above the terrain [m]
  double static_s = 3.0;          ///< standing still at start and end [s]
  double knot_dt_s = 0.2;         ///< B-spline knot spacing [s]
  // Hand-held gait (ignored for the cart). Amplitudes [m] / [rad], step frequency [Hz].
  double step_hz = 1.8;
  double bob_m = 0.015, sway_m = 0.02, roll_rad = 0.03, pitch_rad = 0.02;
  double gait_ramp_s = 1.5;  ///< the gait fades in/out over this time [s]
  // Multirotor flight (ignored otherwise); body_height_m is the cruise height above the terrain.
  // Waves are functions of the arc length s: amplitude [m] / [rad] and wavelength [m]; all fade
  // in over the take-off and out over the landing (takeoff_m of path each).
  double landed_height_m = 0.35;  ///< body height on the ground, before take-off [m]
  double takeoff_m = 2.5;         ///< path over which it climbs to body_height_m [m]
  double altitude_m = 0.4, altitude_wavelength_m = 9.0;  ///< vertical wave
  double weave_m = 0.25, weave_wavelength_m = 5.0;       ///< lateral wave (left axis)
  double yaw_rad = 0.6, yaw_wavelength_m = 6.0;          ///< yaw swing about the heading
  double gravity_mps2 = 9.81;  ///< |g| for the thrust direction (the IMU's) [m/s²]
};

class ScenePath : public Trajectory {
 public:
  /// Throws ConfigError for fewer than two waypoints or non-positive speeds.
  ScenePath(const std::vector<Eigen::Vector2d>& waypoints, const World& world, const RigConfig& rig,
            TimeNs t_begin_ns = 0);

  TimeNs t_begin_ns() const override { return t_begin_ns_; }
  TimeNs t_end_ns() const override { return t_end_ns_; }
  Kinematics at(TimeNs t_ns) const override;

  /// Path length of the body origin [m] (sampled at 100 Hz).
  double length_m() const;
  const RigConfig& rig() const { return rig_; }

 private:
  // The m-th time derivative of all five channels at spline parameter u.
  std::array<double, 5> eval(double u, int m) const;
  RigConfig rig_;
  std::vector<std::array<double, 5>> ctrl_;  ///< x, y, z, yaw, pitch per control point
  TimeNs t_begin_ns_ = 0, t_end_ns_ = 0;
};

}  // namespace lpvimo

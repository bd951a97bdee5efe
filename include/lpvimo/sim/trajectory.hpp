// Ground-truth motion as library code (after GTSAM's Scenario): a trajectory answers, at any time,
// the body pose and its first and second derivatives, from which ideal sensor readings follow.
// Shared by the IMU tests, the simulator and the examples; free of PCL and OpenCV.
#pragma once

#include <Eigen/Core>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/time.hpp"

namespace lpvimo {

/// The body's exact motion at one instant.
struct Kinematics {
  SE3 T_w_b;                                          ///< pose of b in w
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();      ///< velocity of b in w [m/s]
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();      ///< acceleration of b in w [m/s²]
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  ///< angular rate in b [rad/s]
};

/// A smooth (C² in position, C¹ in rotation) ground-truth trajectory over [t_begin, t_end].
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// First and last valid time [ns].
  virtual TimeNs t_begin_ns() const = 0;
  virtual TimeNs t_end_ns() const = 0;
  /// Exact motion at time t_ns; t_ns outside [t_begin, t_end] is an InputError.
  virtual Kinematics at(TimeNs t_ns) const = 0;

  /// The navigation state (biases zero) at t_ns.
  NavState state_at(TimeNs t_ns) const {
    const Kinematics k = at(t_ns);
    NavState s;
    s.t_ns = t_ns;
    s.q_w_b = k.T_w_b.quaternion();
    s.p_w_b = k.T_w_b.translation();
    s.v_w = k.v_w;
    return s;
  }
};

}  // namespace lpvimo

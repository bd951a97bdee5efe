// Motion compensation of a sweep: every point is moved to where it would have been seen from
// the sensor pose at the scan's stamp (the sweep start), rotation and translation.
#pragma once

#include <cstddef>
#include <vector>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo {

/// The body motion during one sweep, supplied by the caller (the Estimator feeds it from IMU
/// propagation). Keeps the LiDAR front end independent of the IMU code.
class ScanMotion {
 public:
  virtual ~ScanMotion() = default;
  /// T_b0_bt: the body pose at `t_s` seconds after the scan stamp, relative to the body pose at
  /// the stamp (so T_start_t(0) = identity).
  virtual SE3 T_start_t(double t_s) const = 0;
};

/// Constant body twist: angular rate `omega_b` [rad/s] and velocity `v_b` [m/s], both in the
/// body frame at the scan start: T_b0_bt = (Exp(ω·t), v·t). The simplest motion model; also
/// what a caller with only the previous scan's velocity can offer.
class ConstantTwistMotion : public ScanMotion {
 public:
  ConstantTwistMotion(const Eigen::Vector3d& omega_b, const Eigen::Vector3d& v_b)
      : omega_b_(omega_b), v_b_(v_b) {}
  SE3 T_start_t(double t_s) const override;

 private:
  Eigen::Vector3d omega_b_;
  Eigen::Vector3d v_b_;
};

/// Motion sampled at discrete times (e.g. the IMU propagation at each IMU sample): poses
/// T_b0_bt at increasing times t_s [s after the scan stamp], interpolated between samples
/// (translation linearly, rotation by slerp) and extrapolated from the nearest segment outside.
class SampledMotion : public ScanMotion {
 public:
  /// Throws InputError when fewer than two samples are given, the sizes differ or the times do
  /// not increase strictly.
  SampledMotion(std::vector<double> t_s, std::vector<SE3> T_b0_bt);
  SE3 T_start_t(double t_s) const override;

 private:
  std::vector<double> t_s_;
  std::vector<SE3> T_b0_bt_;
};

/// Outcome of deskew_scan().
struct DeskewStats {
  bool deskewed = false;           ///< false when the scan had no per-point time (left unchanged)
  std::size_t motion_queries = 0;  ///< distinct point times for which the motion was evaluated
  double max_time_s = 0.0;         ///< latest point time in the sweep [s]
};

/// Moves every point of `scan` (in frame l at its own time) to frame l at the scan stamp:
/// p_l0 = T_b_l⁻¹ · T_b0_bt · T_b_l · p_lt, with `T_b_l` the LiDAR extrinsic.
/// Points sharing one time (one firing) share one motion query. Without per-point time
/// (`has_time == false`) nothing changes and the result says so.
DeskewStats deskew_scan(LidarScan& scan, const ScanMotion& motion, const SE3& T_b_l);

}  // namespace lpvimo

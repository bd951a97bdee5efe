// The body motion during a sweep from IMU propagation, for deskew_scan(): the state at the scan
// stamp is propagated through the raw samples to `knots` evenly spaced times across the sweep,
// and T_b0_bt between knots is interpolated on SE(3) (geodesic: T_k·exp(α·log(T_k⁻¹·T_k+1))).
// With 10 knots over 0.1 s the interpolation error of a 1 rad/s, 2 m/s² motion is far below the
// range noise; the knots cost one propagation per sweep instead of one per point time.
#pragma once

#include <vector>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/imu/imu_propagation.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/lidar/deskew.hpp"

namespace lpvimo {

class ImuScanMotion final : public ScanMotion {
 public:
  /// `start` is the body state at the scan stamp; samples must cover [start, start + sweep_s].
  ImuScanMotion(const NavState& start, const std::vector<ImuSample>& samples, double sweep_s,
                int knots, const PropagationParams& params);
  SE3 T_start_t(double t_s) const override;

 private:
  double dt_s_;
  std::vector<SE3> T_b0_bk_;
};

}  // namespace lpvimo

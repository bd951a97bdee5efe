#include "imu_scan_motion.hpp"

#include <algorithm>
#include <cmath>

namespace lpvimo {

ImuScanMotion::ImuScanMotion(const NavState& start, const std::vector<ImuSample>& samples,
                             double sweep_s, int knots, const PropagationParams& params)
    : dt_s_(sweep_s / (knots - 1)) {
  std::vector<TimeNs> times;
  for (int k = 0; k < knots; ++k) times.push_back(start.t_ns + s_to_ns(k * dt_s_));
  const std::vector<NavState> states = propagate_states(start, samples, times, params);
  const SE3 T_w_b0_inv = start.T_w_b().inverse();
  for (const NavState& s : states) T_b0_bk_.push_back(T_w_b0_inv * s.T_w_b());
}

SE3 ImuScanMotion::T_start_t(double t_s) const {
  const double u = std::clamp(t_s / dt_s_, 0.0, static_cast<double>(T_b0_bk_.size() - 1));
  const std::size_t k = std::min(static_cast<std::size_t>(u), T_b0_bk_.size() - 2);
  const double alpha = u - static_cast<double>(k);
  const SE3& a = T_b0_bk_[k];
  return a * SE3::exp(alpha * (a.inverse() * T_b0_bk_[k + 1]).log());
}

}  // namespace lpvimo

#include "outage_track.hpp"

#include <cmath>
#include <utility>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {

void OutageTrack::start(const NavState& last_good) {
  clear();
  started_ = true;
  anchor_ = last_good;
}

void OutageTrack::set_biases(const Eigen::Vector3d& b_a, const Eigen::Vector3d& b_g) {
  anchor_.b_a = b_a;
  anchor_.b_g = b_g;
  for (NavState& s : poses_) {
    s.b_a = b_a;
    s.b_g = b_g;
  }
}

bool OutageTrack::can_step_to(TimeNs t_ns) const {
  return started_ && !lost_ && !poses_.empty() && t_ns > poses_.back().t_ns &&
         ns_to_s(t_ns - poses_.back().t_ns) <= kMaxStepGapS;
}

// The newest of the track's states (the last good one first among them) at least `baseline_s`
// before t_ns, else the oldest.
const NavState& OutageTrack::reference(TimeNs t_ns, double baseline_s) const {
  const TimeNs latest = t_ns - s_to_ns(baseline_s);
  for (auto it = poses_.rbegin(); it != poses_.rend(); ++it) {
    if (it->t_ns <= latest) return *it;
  }
  return anchor_;
}

std::optional<OutagePlacement> OutageTrack::lose(std::string why) {
  lost_ = true;
  lost_reason_ = std::move(why);
  return std::nullopt;
}

std::optional<OutagePlacement> OutageTrack::step(const LidarFrontend& lidar, const LidarScan& scan,
                                                 double sweep_s,
                                                 const std::vector<ImuSample>& sweep_imu,
                                                 double max_speed_mps) {
  last_step_searched_ = false;
  if (!started_ || lost_ || scan.t_ns <= newest().t_ns) return std::nullopt;
  const NavState from = newest();
  const double dt_s = ns_to_s(scan.t_ns - from.t_ns);
  NavState guess = from;  // the track's velocity and body rate, held
  guess.t_ns = scan.t_ns;
  guess.p_w_b += from.v_w * dt_s;
  guess.q_w_b = Eigen::Quaterniond(from.R_w_b() * so3_exp(omega_b_ * dt_s)).normalized();
  std::optional<OutagePlacement> placed;
  if (can_step_to(scan.t_ns)) {
    try {
      ScanTiming timing;  // not reported
      LidarHealth counts;
      const RegistrationResult reg = lidar.register_from(
          lidar.features(scan, sweep_s, guess, sweep_imu, counts, timing, omega_b_), guess.T_w_b());
      if (can_place(reg) && reg.inliers >= kMinInlierShare * last_inliers_) {
        placed = OutagePlacement{reg, guess, 0.0, counts};
      }
    } catch (const InputError& e) {
      return lose(std::string("a scan could not be processed: ") + e.what());
    }
  }
  if (!placed) {  // the first scan, one after a LiDAR gap, or a step that lost its hold
    last_step_searched_ = true;
    placed = place_after_outage(lidar, scan, sweep_s, sweep_imu, guess, from, max_speed_mps);
    if (!placed)
      return lose("the search placed no pose (none registered, or beyond the speed bound)");
    if (placed->runner_up_ratio >= kAmbiguousInlierRatio) {
      return lose("ambiguous (a distinct pose had " +
                  message_number(std::round(100.0 * placed->runner_up_ratio)) +
                  " % of the best one's inliers)");
    }
    ++searches_;
  }
  NavState& s = placed->state;
  const SE3 T_w_b = body_pose(placed->reg, lidar.T_b_l());
  s.q_w_b = T_w_b.quaternion();
  s.p_w_b = T_w_b.translation();
  const NavState& ref = reference(s.t_ns, kVelocityBaselineS);
  velocity_baseline_s_ = ns_to_s(s.t_ns - ref.t_ns);
  s.v_w = (s.p_w_b - ref.p_w_b) / velocity_baseline_s_;
  if (!s.is_valid() || s.v_w.norm() > max_speed_mps) {
    return lose("the tracked speed " + message_number(s.v_w.norm()) + " m/s exceeds the bound");
  }
  const NavState& rate_ref = reference(s.t_ns, kRateBaselineS);
  omega_b_ = dt_s <= kMaxStepGapS
                 ? Eigen::Vector3d(so3_log(rate_ref.R_w_b().transpose() * s.R_w_b()) /
                                   ns_to_s(s.t_ns - rate_ref.t_ns))
                 : Eigen::Vector3d::Zero();
  last_inliers_ = static_cast<double>(placed->reg.inliers);
  poses_.push_back(s);
  ++steps_;
  // Keep the newest pose at or before the baseline, for the next velocities.
  const TimeNs keep_from = s.t_ns - s_to_ns(kVelocityBaselineS);
  while (poses_.size() > 1 && poses_[1].t_ns <= keep_from) poses_.pop_front();
  return placed;
}

}  // namespace lpvimo

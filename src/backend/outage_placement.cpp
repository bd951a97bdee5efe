#include "outage_placement.hpp"

#include <cmath>
#include <cstdlib>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

constexpr int kYawSteps = 24;  // 15° apart: within the registration's basin at ~10 m ranges

// Yaw offsets nearest first: 0, +15°, −15°, +30°, …, 180°.
std::vector<double> yaw_offsets_rad() {
  std::vector<double> offsets{0.0};
  for (int k = 1; k <= kYawSteps / 2; ++k) {
    const double a = 2.0 * M_PI * k / kYawSteps;
    offsets.push_back(a);
    if (k < kYawSteps / 2) offsets.push_back(-a);
  }
  return offsets;
}

// The registered body pose, with the velocity a constant acceleration since `before` implies.
NavState placed_state(const NavState& from, const RegistrationResult& reg, const SE3& T_b_l,
                      const NavState& before) {
  NavState s = from;
  const SE3 T_w_b = reg.T_m_l * T_b_l.inverse();
  s.q_w_b = T_w_b.quaternion();
  s.p_w_b = T_w_b.translation();
  s.v_w = 2.0 * (s.p_w_b - before.p_w_b) / ns_to_s(s.t_ns - before.t_ns) - before.v_w;
  return s;
}

bool usable(const LidarStep& step) { return step.reg && step.reg->ok() && !step.reg->degenerate(); }

}  // namespace

std::optional<OutagePlacement> place_after_outage(const LidarFrontend& lidar, const LidarScan& scan,
                                                  double sweep_s,
                                                  const std::vector<ImuSample>& sweep_imu,
                                                  const NavState& guess, const NavState& before,
                                                  double max_speed_mps, LidarHealth& health) {
  if (lidar.map_empty() || guess.t_ns <= before.t_ns) return std::nullopt;
  ScanTiming timing;  // a restart is not reported
  // 1. The heading hypotheses, deskewed at the guess.
  std::optional<NavState> best;
  std::size_t best_inliers = 0;
  for (const double offset : yaw_offsets_rad()) {
    NavState hypothesis = guess;
    hypothesis.q_w_b = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0.0, 0.0, offset)) *
                                          guess.q_w_b.toRotationMatrix());
    LidarHealth scratch;
    const LidarStep step =
        lidar.process(scan, sweep_s, hypothesis, nullptr, sweep_imu, scratch, timing);
    if (usable(step) && step.reg->inliers > best_inliers) {
      best_inliers = step.reg->inliers;
      best = placed_state(hypothesis, *step.reg, lidar.T_b_l(), before);
    }
  }
  if (!best) return std::nullopt;
  // 3. Once more, deskewed at the kept hypothesis's pose and velocity.
  const LidarStep step = lidar.process(scan, sweep_s, *best, nullptr, sweep_imu, health, timing);
  if (!usable(step)) return std::nullopt;
  OutagePlacement placed{*step.reg, placed_state(*best, *step.reg, lidar.T_b_l(), before)};
  if (!placed.state.is_valid() || placed.state.v_w.norm() > max_speed_mps) return std::nullopt;
  return placed;
}

}  // namespace lpvimo

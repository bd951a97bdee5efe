// The body followed through an IMU outage by the LiDAR alone.
//
// Without the IMU the restart after an outage had only a constant-velocity guess, which a
// platform leaves within a few seconds (½·a·Δt²: 6 m for 0.5 m/s² over 5 s); in a fuzz of 140
// outage runs, 5 of the 84 with an outage longer than 3 s ended 0.6–2.2 m off, placed at the
// wrong one of a repeating structure or not at all (docs/backend.md). The scans keep coming
// through the outage, so each is registered against the map as it is processed:
// - the first one, and any after a LiDAR gap of more than kMaxStepGapS, by place_after_outage's
//   search (any heading, a wide gate) from the constant-velocity guess;
// - the others by one registration (a step) from the track's last pose, velocity and body rate,
//   0.1 s ahead at 10 Hz, well inside the registration's basin, the sweep deskewed at that
//   velocity and rate (there is no gyro; LidarFrontend::features). A step that fails, or keeps
//   fewer than kMinInlierShare of the last scan's inliers, is searched for instead;
// - an ambiguous or failed search, a scan that cannot be processed, or a speed beyond the bound
//   ends the track for this outage (lost_reason()).
// Each pose's velocity is the mean over the last kVelocityBaselineS of the track, its rate over
// kRateBaselineS: differences over one 0.1 s step carried the registrations' jitter into the
// next deskew, and after a turn the yaw alternated by ±0.4° and the velocity by ±0.14 m/s from
// scan to scan. The first scan after the outage is then one more step, deskewed with the IMU
// again, and places the restart state (Estimator::reinitialize).
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "lidar_frontend.hpp"
#include "outage_placement.hpp"

namespace lpvimo {

class OutageTrack {
 public:
  /// Scans further apart than this start a new search instead of a step [s].
  static constexpr double kMaxStepGapS = 0.5;
  /// The velocity of a tracked pose is the mean over this much of the track [s].
  static constexpr double kVelocityBaselineS = 0.5;
  /// The body rate the next sweep is deskewed and predicted with: the mean over this much [s].
  static constexpr double kRateBaselineS = 0.2;
  /// A step with fewer inliers than this share of the last placed scan's has slipped (in a
  /// 4.6 rad/s turn on scene d a step kept 0.66 of them, 20° off, and the track ran away):
  /// the scan is searched for instead.
  static constexpr double kMinInlierShare = 0.75;

  /// A new track from the last good state before the outage (its biases are carried along).
  void start(const NavState& last_good);
  /// Whether the track began at this last good state (a new outage needs start()).
  bool started_at(TimeNs last_good_ns) const { return started_ && anchor_.t_ns == last_good_ns; }
  void clear() { *this = OutageTrack(); }
  /// Replaces the biases the track carries (a restart reset a diverged one): the step that
  /// places the first scan after the outage deskews its sweep with the IMU and these biases.
  void set_biases(const Eigen::Vector3d& b_a, const Eigen::Vector3d& b_g);

  /// The pose the next step starts from: the newest tracked one, or the last good state.
  const NavState& newest() const { return poses_.empty() ? anchor_ : poses_.back(); }
  bool has_poses() const { return !poses_.empty(); }
  /// Scans placed so far, and how many of them by a search.
  std::size_t steps() const { return steps_; }
  std::size_t searches() const { return searches_; }
  /// A step (not a search) would place the scan at `t_ns`.
  bool can_step_to(TimeNs t_ns) const;
  bool lost() const { return lost_; }
  /// Why the track was lost ("" while it is not).
  const std::string& lost_reason() const { return lost_reason_; }
  /// Whether the last step() ran a search (successful or not).
  bool last_step_searched() const { return last_step_searched_; }
  /// The time the newest pose's velocity is the mean over [s]: kVelocityBaselineS along the
  /// track, shorter at its start and longer across a LiDAR gap.
  double newest_velocity_baseline_s() const { return velocity_baseline_s_; }

  /// Registers `scan` (sweep `sweep_s`, `sweep_imu` the samples across it, empty inside the
  /// outage) as above and appends its pose. The placement's state has the track's mean
  /// velocity; `runner_up_ratio` is that of a search (0 for a step). Nothing, and the track is
  /// lost, when the registration fails, is ambiguous, or the speed exceeds `max_speed_mps`.
  std::optional<OutagePlacement> step(const LidarFrontend& lidar, const LidarScan& scan,
                                      double sweep_s, const std::vector<ImuSample>& sweep_imu,
                                      double max_speed_mps);

 private:
  const NavState& reference(TimeNs t_ns, double baseline_s) const;
  std::optional<OutagePlacement> lose(std::string why);

  bool started_ = false, lost_ = false, last_step_searched_ = false;
  std::string lost_reason_;
  std::size_t steps_ = 0, searches_ = 0;
  double last_inliers_ = 0.0;  ///< of the last placed scan
  double velocity_baseline_s_ = 0.0;
  Eigen::Vector3d omega_b_ = Eigen::Vector3d::Zero();  ///< mean body rate [rad/s]
  NavState anchor_;                                    ///< the last good state before the outage
  std::deque<NavState> poses_;  ///< tracked states, oldest first (≥ kVelocityBaselineS kept)
};

}  // namespace lpvimo

// Where the body is after an IMU outage, from one LiDAR scan: the search that starts the
// outage track (outage_track.hpp) and places the restart when no track reaches its scan.
//
// Through an outage the motion is unknown: the IMU that would carry the pose across it is what
// is missing. The first scan after it is registered against the local map alone (the
// prediction is a starting point, not a prior):
// 1. Heading: a ground vehicle turns by tens of degrees in a second or two, beyond a scan
//    registration's basin, so the constant-velocity guess is tried at yaw offsets every 15°
//    around the full circle (the features extracted once, deskewed at the guess). Each is
//    registered on every 4th feature, and the best ones (by those inliers) again on all
//    features from where they ended, until 3 of them end at distinct poses: the basin is the
//    scene's geometry, which a quarter of the features holds (the longest estimator call of a
//    fuzz run fell from 1.3 s to about 0.5 s at the median, the placements within 0.9 mm;
//    docs/backend.md). A sparse scan (fewer than 800 features at the default 50
//    correspondences), or one whose thinned registrations all fail, has every hypothesis
//    registered on all features. A hypothesis counts when its registration succeeds without
//    a degenerate direction; the one with the most inliers is kept. From a single starting point
//    the registration converged 1.7 m and 90° off a turned pose and still reported success
//    (tests/backend/ outage_placement_test.cpp). The right pose had 1.4–1.9× the inliers of any
//    other in the three cases looked at with a 1 m gate (that test, and on scene a a 2 s outage in
//    a 90° turn and a 4 s one from rest).
// 2. Ambiguity: the best distinct pose (more than 0.3 m or 5° away) among the refined ones
//    and its share of the best's inliers are returned; at kAmbiguousInlierRatio or more the place
//    may be symmetric enough to confuse them, and the estimator does not use the placement (it says
//    so in Health::last_event). Placing the best instead was measured worse on the outages of 3 s
//    or less: in a fuzz of 140 outage runs on scenes a–d no such run ended more than 0.12 m
//    off with this rule, and one 9.9 m off without it (scene c, a 1.9 s outage on the court).
// 3. Velocity: the mean velocity through the outage, Δp/Δt from the last good state to the
//    registered position. It lies among the speeds driven, where a constant-acceleration
//    extrapolation 2·Δp/Δt − v_before overshoots: backwards for a stop inside the outage. Its
//    σ (set by the caller) covers both rest and twice the mean, and that extrapolation.
// 4. Deskew: the kept hypothesis is registered once more with the sweep deskewed at that pose
//    and velocity. A sweep deskewed at a cart's old rest, 0.6 m/s too slow, put the scan 3 cm
//    short, and the window then took half the speed.
// Its reach: any heading, and a position within about lidar.outage_search_radius_m of the
// constant-velocity guess; the registrations start with that neighbour gate (3 m by default:
// the guess is off by ½·a·Δt²) and take 20 more iterations than a scan's.
#pragma once

#include <optional>
#include <vector>

#include "lidar_frontend.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/lidar/scan_registration.hpp"

namespace lpvimo {

/// A distinct pose with this share of the best's inliers makes the placement ambiguous: the
/// estimator then restarts without it (reported in Health::last_event).
constexpr double kAmbiguousInlierRatio = 0.8;

/// A state placed by a scan registration after an IMU outage.
struct OutagePlacement {
  RegistrationResult reg;  ///< of the final pass (its measurement is the state's LiDAR factor)
  NavState state;          ///< registered pose, mean velocity through the outage, biases of `guess`
  double runner_up_ratio = 0.0;  ///< best distinct pose's inliers / the placed one's (0: none)
  LidarHealth counts;  ///< the final pass's points dropped and scans without time, to count
                       ///< into Health::lidar_frontend when the placement is used
};

/// A registration that can place a state: it succeeded without a degenerate direction.
bool can_place(const RegistrationResult& r);
/// The body pose a registration gives (its T_m_l, the map frame being the world frame).
SE3 body_pose(const RegistrationResult& r, const SE3& T_b_l);

/// Registers `scan` (stamp guess.t_ns, sweep `sweep_s`, `sweep_imu` the samples across it) as
/// above, from `guess` (pose, velocity and biases at the scan stamp) after the last good state
/// `before`. Nothing when the map is empty, when no hypothesis counts, when the mean speed
/// through the outage exceeds `max_speed_mps`, or when the scan cannot be processed (an
/// InputError).
std::optional<OutagePlacement> place_after_outage(const LidarFrontend& lidar, const LidarScan& scan,
                                                  double sweep_s,
                                                  const std::vector<ImuSample>& sweep_imu,
                                                  const NavState& guess, const NavState& before,
                                                  double max_speed_mps);

}  // namespace lpvimo

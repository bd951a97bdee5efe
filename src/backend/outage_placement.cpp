#include "outage_placement.hpp"

#include <algorithm>
#include <cmath>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

constexpr int kYawSteps = 24;  // 15° apart: within the registration's basin at ~10 m ranges
constexpr double kDistinctDistanceM = 0.3, kDistinctAngleRad = 5.0 * M_PI / 180.0;
// The hypotheses are first registered on every kCoarseStride-th feature, and the best of them
// again on all features until kRefined end at distinct poses: a hypothesis's basin is the
// scene's geometry, which a quarter of the features still holds, and that pass costs a quarter.
constexpr std::size_t kCoarseStride = 4;
constexpr std::size_t kRefined = 3;
// Thinned features per correspondence the registration needs at least: below, a scan is not
// thinned (the registration fails under min_correspondences at any iteration).
constexpr std::size_t kThinnedPerCorrespondence = 4;

// Every stride-th point of each feature cloud.
ScanFeatures thinned(const ScanFeatures& f, std::size_t stride) {
  ScanFeatures out;
  for (std::size_t i = 0; i < f.edges.size(); i += stride) out.edges.push_back(f.edges[i]);
  for (std::size_t i = 0; i < f.planes.size(); i += stride) out.planes.push_back(f.planes[i]);
  return out;
}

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

bool distinct(const SE3& a, const SE3& b) {
  return (a.translation() - b.translation()).norm() > kDistinctDistanceM ||
         so3_log(a.rotation().transpose() * b.rotation()).norm() > kDistinctAngleRad;
}

// The registered body pose, with the mean velocity since `before`.
NavState placed_state(const NavState& from, const SE3& T_w_b, const NavState& before) {
  NavState s = from;
  s.q_w_b = T_w_b.quaternion();
  s.p_w_b = T_w_b.translation();
  s.v_w = (s.p_w_b - before.p_w_b) / ns_to_s(s.t_ns - before.t_ns);
  return s;
}

// The thinned registrations ranked by their inliers, each again on all of `features` from
// where it ended, until kRefined of the refined poses are distinct (or none is left): two
// hypotheses that end apart on the thinned features may still meet on all of them, and the
// ambiguity test needs the distinct runner-up among the refined ones.
std::vector<RegistrationResult> refined_best(const LidarFrontend& lidar,
                                             const ScanFeatures& features,
                                             const RegistrationConfig& config,
                                             const std::vector<RegistrationResult>& on_thinned) {
  std::vector<const RegistrationResult*> ranked;
  for (const RegistrationResult& r : on_thinned) {
    if (can_place(r)) ranked.push_back(&r);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const RegistrationResult* a, const RegistrationResult* b) {
                     return a->inliers > b->inliers;
                   });
  std::vector<RegistrationResult> refined;
  std::vector<SE3> started_from, distinct_poses;
  for (const RegistrationResult* r : ranked) {
    if (distinct_poses.size() == kRefined) break;
    const SE3 start = body_pose(*r, lidar.T_b_l());
    if (std::any_of(started_from.begin(), started_from.end(),
                    [&](const SE3& T) { return !distinct(T, start); })) {
      continue;  // its thinned pass ended where a refined one started
    }
    started_from.push_back(start);
    refined.push_back(lidar.register_from(features, start, &config));
    if (!can_place(refined.back())) continue;
    const SE3 end = body_pose(refined.back(), lidar.T_b_l());
    if (std::all_of(distinct_poses.begin(), distinct_poses.end(),
                    [&](const SE3& T) { return distinct(T, end); })) {
      distinct_poses.push_back(end);
    }
  }
  return refined;
}

}  // namespace

// Not `converged`: a hypothesis that starts metres from the answer may still be moving when the
// iterations end (a 4 s outage from rest: the right pose, 2.3 m from the guess, was after 30).
bool can_place(const RegistrationResult& r) { return r.ok() && !r.degenerate(); }

SE3 body_pose(const RegistrationResult& r, const SE3& T_b_l) { return r.T_m_l * T_b_l.inverse(); }

std::optional<OutagePlacement> place_after_outage(const LidarFrontend& lidar, const LidarScan& scan,
                                                  double sweep_s,
                                                  const std::vector<ImuSample>& sweep_imu,
                                                  const NavState& guess, const NavState& before,
                                                  double max_speed_mps) {
  if (lidar.map_empty() || guess.t_ns <= before.t_ns) return std::nullopt;
  ScanTiming timing;  // a restart is not reported
  try {
    // 1. The heading hypotheses, on the features deskewed at the guess.
    LidarHealth scratch;
    const ScanFeatures at_guess = lidar.features(scan, sweep_s, guess, sweep_imu, scratch, timing);
    // A gate as wide as the guess's uncertainty, and the iterations to travel it (0.5 m per
    // step at the default clamp) and refine. With a scan's 1 m gate, 12 of a fuzz's 140 outage
    // runs ended more than 0.1 m off; with 3 m, 6 (docs/backend.md).
    RegistrationConfig wide = lidar.config().registration;
    wide.coarse_neighbor_distance_m =
        std::max(wide.coarse_neighbor_distance_m, lidar.config().outage_search_radius_m);
    wide.max_iterations += 20;
    const auto register_hypotheses = [&](const ScanFeatures& f) {
      std::vector<RegistrationResult> out;
      for (const double offset : yaw_offsets_rad()) {
        const SE3 T_w_b(so3_exp(Eigen::Vector3d(0.0, 0.0, offset)) * guess.R_w_b(), guess.p_w_b);
        out.push_back(lidar.register_from(f, T_w_b, &wide));
      }
      return out;
    };
    std::vector<RegistrationResult> results;  // registered on all features
    if (at_guess.edges.size() + at_guess.planes.size() >=
        kCoarseStride * kThinnedPerCorrespondence * wide.min_correspondences) {
      results = refined_best(lidar, at_guess, wide,
                             register_hypotheses(thinned(at_guess, kCoarseStride)));
    }
    // A sparse scan, or one whose thinned registrations all failed: every hypothesis on all
    // features, as before the thinned pass.
    if (std::none_of(results.begin(), results.end(), can_place)) {
      results = register_hypotheses(at_guess);
    }
    const RegistrationResult* best = nullptr;
    for (const RegistrationResult& r : results) {
      if (can_place(r) && (!best || r.inliers > best->inliers)) best = &r;
    }
    if (!best) return std::nullopt;
    // 2. The best distinct pose's share of the best's inliers.
    const SE3 T_best = body_pose(*best, lidar.T_b_l());
    double runner_up = 0.0;
    for (const RegistrationResult& r : results) {
      if (can_place(r) && distinct(body_pose(r, lidar.T_b_l()), T_best)) {
        runner_up = std::max(runner_up, static_cast<double>(r.inliers) / best->inliers);
      }
    }
    // 3. The mean velocity through the outage.
    const NavState kept = placed_state(guess, T_best, before);
    if (!kept.is_valid() || kept.v_w.norm() > max_speed_mps) return std::nullopt;
    // 4. Once more, deskewed at the kept hypothesis's pose and velocity.
    LidarHealth final_pass;
    const RegistrationResult reg = lidar.register_from(
        lidar.features(scan, sweep_s, kept, sweep_imu, final_pass, timing), kept.T_w_b());
    if (!can_place(reg)) return std::nullopt;
    OutagePlacement placed{reg, placed_state(kept, body_pose(reg, lidar.T_b_l()), before),
                           runner_up, final_pass};
    if (!placed.state.is_valid() || placed.state.v_w.norm() > max_speed_mps) return std::nullopt;
    return placed;
  } catch (const InputError&) {
    return std::nullopt;  // e.g. an IMU gap inside the sweep: the fallback restart takes over
  }
}

}  // namespace lpvimo

// Pairing of a reference and an estimate pose by pose, as evo's sync.associate_trajectories does.
#pragma once

#include <cstddef>
#include <vector>

#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo {

/// Options of timestamp association.
struct AssociationOptions {
  double max_diff_s = 0.01;  ///< largest accepted |t_ref − (t_est + offset)| [s]; ≥ 2^63 ns
                             ///< (9.2e9 s, e.g. infinity) accepts any difference
  double offset_s = 0.0;     ///< added to every estimate stamp before matching [s]; finite, and
                             ///< the shifted stamps must stay within int64 ns
};

/// Matched poses: ref.T_w_b[k] and est.T_w_b[k] belong together.
struct Association {
  PoseTrajectory ref;                  ///< matched reference poses (with their stamps)
  PoseTrajectory est;                  ///< matched estimate poses (with their own stamps)
  std::vector<std::size_t> ref_index;  ///< index of each match in the input reference
  std::vector<std::size_t> est_index;  ///< index of each match in the input estimate
  std::size_t ref_total = 0;           ///< poses in the input reference
  std::size_t est_total = 0;           ///< poses in the input estimate
};

/// Stamped trajectories: each estimate pose is matched to the nearest reference stamp (earlier on
/// ties) and kept when within max_diff_s; when the estimate is strictly longer, each reference
/// pose to the nearest estimate stamp instead — evo's rule, so a pose of the trajectory searched
/// may be matched twice. Stamps are compared in integer ns. Unstamped (KITTI) trajectories are
/// paired by index and must have equal length. InputError when only one is stamped, the lengths
/// differ (by index), nothing matches, max_diff_s is negative or NaN, or the offset is not finite
/// or moves a stamp outside int64 ns.
Association associate(const PoseTrajectory& ref, const PoseTrajectory& est,
                      const AssociationOptions& options = {});

}  // namespace lpvimo

// Pairing of a reference and an estimate pose by pose, as evo's sync.associate_trajectories does.
#pragma once

#include <cstddef>
#include <vector>

#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo {

/// Options of timestamp association.
struct AssociationOptions {
  double max_diff_s = 0.01;  ///< largest accepted |t_ref − (t_est + offset)| [s]
  double offset_s = 0.0;     ///< added to every estimate stamp before matching [s]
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

/// Stamped trajectories: each pose of the shorter one is matched to the nearest stamp of the
/// longer one (earlier on ties) and kept when within max_diff_s — evo's rule, so a long pose may
/// be matched twice. Stamps are compared in integer ns. Unstamped (KITTI) trajectories are paired
/// by index and must have equal length. InputError when only one is stamped, the lengths differ
/// (by index), or nothing matches.
Association associate(const PoseTrajectory& ref, const PoseTrajectory& est,
                      const AssociationOptions& options = {});

}  // namespace lpvimo

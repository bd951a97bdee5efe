// Absolute and relative pose errors computed the way evo computes them (evo/core/metrics.py):
// APE translation ‖p_est − p_ref‖ after alignment, RPE error E = (Q_i⁻¹Q_j)⁻¹(P_i⁻¹P_j) with Q the
// reference and P the estimate, pairs chosen by evo's consecutive-pair filters.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo {

/// Summary statistics of an error series, as evo reports them (std with divisor n, median the
/// mean of the two middle values for even n).
struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double stddev = 0.0;  ///< standard deviation, divisor n (evo's "std")
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;  ///< sum of squared errors
};

/// Statistics of `errors`; InputError when empty.
ErrorStats compute_stats(const std::vector<double>& errors);

/// Absolute pose error of an aligned estimate matched pose by pose to the reference.
struct ApeResult {
  std::vector<Eigen::Vector3d> translation_xyz_m;  ///< p_est − p_ref per pose [m]
  std::vector<double> translation_m;               ///< ‖p_est − p_ref‖ [m]
  std::vector<double> rotation_rad;  ///< angle of R_est⁻¹·R_ref [rad] (evo: rotation_angle_rad)
  ErrorStats translation;            ///< of translation_m [m]
  ErrorStats rotation;               ///< of rotation_rad [rad]
  /// RMSE of each component of translation_xyz_m [m] (in the reference frame): which axis the
  /// error lies on; the squares sum to translation.rmse².
  Eigen::Vector3d translation_axis_rmse_m = Eigen::Vector3d::Zero();
};

/// APE of equally long, matched trajectories (InputError otherwise).
ApeResult compute_ape(const PoseTrajectory& ref, const PoseTrajectory& est_aligned);

/// Unit of the RPE delta.
enum class RpeUnit { kFrames, kMeters };
/// Which trajectory's path the metre pairs follow (evo's default: the estimate).
enum class RpePairsFrom { kEstimate, kReference };

/// "f"/"frames" or "m"/"meters"; "estimate" or "reference". ConfigError otherwise.
RpeUnit parse_rpe_unit(std::string_view name);
RpePairsFrom parse_rpe_pairs(std::string_view name);

/// Options of the relative pose error.
struct RpeOptions {
  double delta = 1.0;  ///< in frames (integer) or metres of travelled path
  RpeUnit unit = RpeUnit::kFrames;
  RpePairsFrom pairs_from = RpePairsFrom::kEstimate;
  bool all_pairs = false;  ///< every start index instead of consecutive sub-sequences
  double rel_tol = 0.1;    ///< all_pairs in metres: accept |path − delta| ≤ rel_tol·delta
};

/// Index pairs (i, j) of a pose sequence for the given delta, following evo's filters:
/// frames: consecutive (0, d), (d, 2d), … or all (i, i + d); metres, consecutive: walk the path,
/// record an index each time the distance travelled since the last record reaches delta (the
/// first record is the first index whose path from the start reaches delta) and pair consecutive
/// records; metres, all pairs: for each i the first j whose path length from i is closest to
/// delta (np.argmin: the lowest index on a tie), kept when within the tolerance. InputError when
/// no pair results (also for a delta in frames of the length or more).
std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const PoseTrajectory& trajectory,
                                                           const RpeOptions& options);

/// Relative pose error over the pairs.
struct RpeResult {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::vector<double> translation_m;  ///< ‖trans(E)‖ [m]
  std::vector<double> rotation_rad;   ///< angle of rot(E) [rad]
  ErrorStats translation;
  ErrorStats rotation;
};

/// RPE of equally long, matched trajectories.
RpeResult compute_rpe(const PoseTrajectory& ref, const PoseTrajectory& est,
                      const RpeOptions& options);

/// Rotation angle [rad] of a (nearly) orthonormal 3×3 block, through its normalized quaternion.
double rotation_angle_rad(const Eigen::Matrix3d& R);

}  // namespace lpvimo

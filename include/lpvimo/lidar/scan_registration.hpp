// Scan-to-map registration: point-to-line (edges) and point-to-plane (planes) residuals against
// the local map, robust (Cauchy) weights, a Gauss-Newton/Levenberg-Marquardt solve on the 6-DoF
// pose with Eigen, correspondences re-found every iteration, and degeneracy-aware output.
#pragma once

#include <cstddef>
#include <string>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/lidar/degeneracy.hpp"
#include "lpvimo/lidar/feature_extractor.hpp"
#include "lpvimo/lidar/local_map.hpp"

namespace lpvimo {

class ConfigReader;

/// Registration settings.
struct RegistrationConfig {
  int max_iterations = 30;  ///< Gauss-Newton iterations at most
  int knn = 5;              ///< map neighbours per line / plane fit
  /// Neighbour gate [m]: the k-th neighbour must be closer than this. Starts at
  /// `coarse_neighbor_distance_m` and shrinks to `neighbor_distance_m` (coarse to fine), which
  /// widens the basin of convergence for poor initial guesses.
  double coarse_neighbor_distance_m = 1.0;
  double neighbor_distance_m = 1.0;  ///< final neighbour gate [m]
  double gate_shrink = 0.7;          ///< gate ← max(final, gate·shrink) after each iteration
  /// Correspondences are searched again only when the gate changed or the pose moved more than
  /// this since the last search [m] / [rad]; otherwise Gauss-Newton iterates on the same matches.
  double rematch_translation_m = 0.01;
  double rematch_rotation_rad = 0.001;
  double plane_thickness_m = 0.1;         ///< neighbours farther from their plane: no plane [m]
  double line_eigen_ratio = 3.0;          ///< largest / second covariance eigenvalue for a line
  double robust_scale_m = 0.1;            ///< Cauchy loss scale [m]
  double point_noise_m = 0.05;            ///< residual standard deviation for the information [m]
  double inlier_threshold_m = 0.2;        ///< |r| below this is an inlier for the fitness [m]
  std::size_t min_correspondences = 50;   ///< fewer: registration fails
  double min_inlier_ratio = 0.0;          ///< inliers / features below this: fail (0 = off)
  double max_step_translation_m = 0.5;    ///< per-iteration step clamp [m]
  double max_step_rotation_rad = 0.1;     ///< per-iteration step clamp [rad]
  double converged_translation_m = 1e-4;  ///< stop when the step is below both [m]
  double converged_rotation_rad = 1e-5;   ///< ... and [rad]
  DegeneracyConfig degeneracy;            ///< degeneracy rule

  /// Reads the keys above (all optional; `degeneracy` is a section); throws ConfigError.
  static RegistrationConfig load(const ConfigReader& reader);
  /// Throws ConfigError when a value is out of range.
  void validate() const;
};

/// Why a registration failed.
enum class RegistrationStatus {
  kOk,
  kEmptyMap,               ///< the local map has no points
  kTooFewCorrespondences,  ///< fewer than min_correspondences usable matches
  kLowInlierRatio,         ///< too many features without a good match
};

/// Human-readable name of a status.
const char* to_string(RegistrationStatus status);

/// A Gaussian prior on the LiDAR pose (e.g. the IMU prediction with its propagated covariance).
/// With it the registration solves the maximum a posteriori problem: weakly observed directions
/// are regularised by the prior instead of being cut off by solution remapping.
struct RegistrationPrior {
  SE3 T_m_l;                                ///< prior mean
  Matrix6d information = Matrix6d::Zero();  ///< of T_m_l in [δp, δθ] (positive definite)
};

/// Output of one registration.
struct RegistrationResult {
  RegistrationStatus status = RegistrationStatus::kEmptyMap;
  std::string message;  ///< why it failed (empty on success)
  SE3 T_m_l;            ///< LiDAR pose in the local-map frame (the guess if matching failed)
  /// The LiDAR-only measurement for a pose factor: equals T_m_l without a prior; with one, it is
  /// T_m_l ⊞ (−H⁺·g), the minimum of the LiDAR cost's quadratic model at T_m_l, so that a factor
  /// (measurement_T_m_l, information) next to the prior does not count the prior twice.
  SE3 measurement_T_m_l;
  /// Information of the measurement in [δp, δθ] order, H/σ², reduced along degenerate
  /// directions.
  Matrix6d information = Matrix6d::Zero();
  Matrix6d information_unreduced = Matrix6d::Zero();  ///< H/σ² before the reduction
  DegeneracyAnalysis degeneracy;          ///< eigenvalues, directions, what is degenerate
  std::size_t edge_correspondences = 0;   ///< at the final pose
  std::size_t plane_correspondences = 0;  ///< at the final pose
  std::size_t inliers = 0;                ///< correspondences with |r| < inlier_threshold_m
  double fitness_rms_m = 0.0;       ///< RMS point-to-plane residual of inlier plane matches [m]
  int iterations = 0;               ///< Gauss-Newton iterations run
  int correspondence_searches = 0;  ///< how many of them searched the map again
  bool converged = false;           ///< the last step was below the convergence thresholds

  bool ok() const { return status == RegistrationStatus::kOk; }
  bool degenerate() const { return degeneracy.num_degenerate > 0; }
};

/// Aligns `features` (frame l) to `map` starting from `T_m_l_guess`, optionally with a prior.
RegistrationResult register_scan(const ScanFeatures& features, const LocalMap& map,
                                 const SE3& T_m_l_guess, const RegistrationConfig& config,
                                 const RegistrationPrior* prior = nullptr);

}  // namespace lpvimo

// The velocity error of a camera trajectory whose rotations are right, from its feature tracks
// (docs/vision.md §"Velocity from tracks"): what a visual-inertial window needs when a wrong
// velocity entered it (a blind stretch on the IMU alone, a knock). Over a few seconds the IMU
// propagates attitude well and position with an error dominated by the velocity error at its
// start, p_true(t) = p(t) + δp + δv·t; δp is a gauge (it moves every landmark with it), δv is
// what the window's triangulations, made on those same poses, cannot see.
//
// Model: each track is a landmark θ = (m_x, m_y, ρ) anchored at its first view a: the point
// at inverse depth ρ along the ray m̄ = (m_x, m_y, 1) of a's camera (m starts at a's observed
// point and is free, so that every view, the anchor's too, has its own independent noise).
// View k, with camera centre c_k, rotation R_k (world from camera) and time t_k, sees
//   P_k  = R_kᵀ·(c_a − c_k + δv·(t_a − t_k) + R_a·m̄/ρ)           (camera frame, P = (X, Y, Z))
//   r_k  = (X/Z, Y/Z) − x_k                                       (normalized plane)
//   ∂r_k/∂δv = Jπ·R_kᵀ·(t_a − t_k),   Jπ = [1/Z, 0, −X/Z²; 0, 1/Z, −Y/Z²],
//   ∂r_k/∂m  = Jπ·R_kᵀ·R_a·[e_x e_y]/ρ,   ∂r_k/∂ρ = −Jπ·R_kᵀ·R_a·m̄/ρ²
// (at the anchor itself r_a = m − x_a). Unknowns: δv (3) and θ per track. Levenberg-Marquardt
// on the Huber-weighted residuals, each step solved by eliminating the landmarks (3×3 blocks,
// a 3×3 Schur complement). Each ρ starts at the best of a geometric ladder of depths with
// δv = 0; tracks with a view behind a camera or an error above outlier_rad are then dropped
// and the solve repeated.
//
// Observability: with the IMU's positions on a straight line at constant velocity v, δv = s·v
// only rescales the scene (the monocular scale): that direction is flat, and `information`
// says so (a small eigenvalue); rotations and accelerations make it observable.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "lpvimo/core/se3.hpp"

namespace lpvimo {

/// One view of a track: the camera's pose in the world (the window's estimate), the time
/// relative to any fixed reference [s], the undistorted normalized point.
struct TimedView {
  SE3 T_w_c;
  double t_s = 0.0;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
};

struct VelocityFromTracksConfig {
  int iterations = 15;         ///< Levenberg-Marquardt iterations per pass
  double huber_rad = 0.005;    ///< Huber threshold on the normalized plane (≈ 1 px)
  double outlier_rad = 0.015;  ///< a track with a view beyond this is dropped (≈ 3 px)
  double min_depth_m = 0.1;    ///< every view sees the point at least this far in front
  double max_depth_m = 200.0;  ///< anchor depth limit of the initial search
  int min_tracks = 8;          ///< fewer inlier tracks: no estimate
};

struct VelocityFromTracks {
  bool ok = false;  ///< an estimate from at least min_tracks inlier tracks
  Eigen::Vector3d dv_w = Eigen::Vector3d::Zero();  ///< correction to add to the velocities
  /// Information of dv_w for a unit σ on the normalized plane (scale by (f/σ_px)² for pixels);
  /// the landmarks eliminated.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  int tracks_used = 0;
  int tracks_dropped = 0;  ///< as outliers (a view behind a camera or beyond outlier_rad)
  double rms_rad = 0.0;    ///< of the inlier residuals, normalized plane
  /// The Huber cost (normalized plane², unit σ) of the inliers at dv_w, and the same tracks'
  /// best fit with δv = 0: their difference is the likelihood ratio of the correction (scale by
  /// (f/σ_px)² for σ² units).
  double cost = 0.0;
  double cost_at_zero = 0.0;
};

/// Tracks with fewer than two views, or whose views all share one time, carry no information
/// and are skipped. InputError for non-finite views or a config with non-positive limits.
VelocityFromTracks velocity_from_tracks(const std::vector<std::vector<TimedView>>& tracks,
                                        const VelocityFromTracksConfig& config = {});

/// The model's residual r_k of `view` for the landmark θ = (m_x, m_y, ρ) anchored at `anchor`,
/// at dv_w, with its Jacobians (either may be null): false, r untouched, when the point is not
/// at least min_depth_m in front of the view's camera.
bool velocity_track_residual(const TimedView& anchor, const TimedView& view,
                             const Eigen::Vector3d& dv_w, const Eigen::Vector3d& landmark,
                             double min_depth_m, Eigen::Vector2d* r,
                             Eigen::Matrix<double, 2, 3>* J_dv,
                             Eigen::Matrix<double, 2, 3>* J_landmark);

}  // namespace lpvimo

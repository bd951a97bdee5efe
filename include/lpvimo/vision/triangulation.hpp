// Triangulation of one landmark from its normalized observations in several camera poses
// (docs/vision.md §"Triangulation"), the initial value of a reprojection factor's inverse depth.
//
// The point closest to all rays, then Gauss-Newton on the normalized-plane error:
//   each view k, centre c_k, unit world ray b_k, camera point P_k = R_ckw·p + t_ckw = (X, Y, Z),
//   observed (x_k, y_k):
//   start      Σ_k (I − b_k·b_kᵀ)·p = Σ_k (I − b_k·b_kᵀ)·c_k   (singular: all rays parallel);
//   GN         r_k = (X/Z − x_k, Y/Z − y_k),  ∂r_k/∂p = Jπ(P_k)·R_ckw.
// Then the checks, each with its own status: every view sees the point in front (Z ≥
// min_depth_m), the anchor (first view) depth at most max_depth_m, the parallax (the largest
// angle at the point between the ray to the anchor's centre and to another view's centre) at
// least min_parallax_rad, and every view's angular error at most max_error_rad.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "lpvimo/core/se3.hpp"

namespace lpvimo {

/// One observation: the camera's pose in the world and the undistorted normalized point.
struct BearingView {
  SE3 T_w_c;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
};

struct TriangulationConfig {
  double min_parallax_rad = 0.01;  ///< ≈ 0.57°: below, the depth is mostly noise
  double min_depth_m = 0.1;        ///< in front of every view by at least this
  double max_depth_m = 100.0;      ///< anchor depth limit
  double max_error_rad = 0.005;    ///< angular error of every view (≈ 1 px at f = 200 px)
  int gauss_newton_iterations = 5;
};

enum class TriangulationStatus {
  kOk,
  kTooFewViews,   ///< fewer than two views
  kDegenerate,    ///< the rays are parallel: no finite closest point
  kLowParallax,   ///< parallax below min_parallax_rad
  kBehindCamera,  ///< some view sees the point closer than min_depth_m or behind it
  kTooFar,        ///< anchor depth above max_depth_m
  kLargeError,    ///< some view's angular error above max_error_rad
};

const char* to_string(TriangulationStatus status);

struct Triangulation {
  TriangulationStatus status = TriangulationStatus::kTooFewViews;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();  ///< the landmark in the world (when computed)
  double anchor_depth_m = 0.0;                    ///< Z in the first view's camera frame
  double parallax_rad = 0.0;
  double max_error_rad = 0.0;  ///< the largest angular error over the views
  bool ok() const { return status == TriangulationStatus::kOk; }
};

/// The parallax of a point seen from `views`: the largest angle at p_w between the ray to the
/// first view's camera centre and the ray to another's [rad] (0 for fewer than two views).
double parallax_rad(const Eigen::Vector3d& p_w, const std::vector<BearingView>& views);

/// InputError for non-finite views or a config with non-positive limits; every geometric
/// failure is a status, not an exception.
Triangulation triangulate(const std::vector<BearingView>& views,
                          const TriangulationConfig& config = {});

}  // namespace lpvimo

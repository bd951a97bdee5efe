// Pinhole camera with radial-tangential (plumb-bob, EuRoC "radial-tangential") distortion.
//
//   normalized undistorted (x, y) → r² = x² + y²,  radial = 1 + k1·r² + k2·r⁴
//   x_d = x·radial + 2·p1·x·y + p2·(r² + 2x²)
//   y_d = y·radial + p1·(r² + 2y²) + 2·p2·x·y
//   u = fx·x_d + cx,  v = fy·y_d + cy          (pixels; x right, y down, z forward)
#pragma once

#include <Eigen/Core>

namespace lpvimo {

class ConfigReader;
struct CameraCalib;

/// Intrinsics of one camera image (for a polarization camera: of the half-resolution outputs).
struct PinholeRadtanCamera {
  int width = 0;              ///< image width, px
  int height = 0;             ///< image height, px
  double fx = 1.0;            ///< focal length, px
  double fy = 1.0;            ///< focal length, px
  double cx = 0.0;            ///< principal point, px
  double cy = 0.0;            ///< principal point, px
  double k1 = 0.0, k2 = 0.0;  ///< radial coefficients
  double p1 = 0.0, p2 = 0.0;  ///< tangential coefficients

  /// Distorts a normalized point; optionally the 2×2 Jacobian d(x_d)/d(x).
  Eigen::Vector2d distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* d_xd_d_xy = nullptr) const;
  /// Normalized undistorted point → pixel.
  Eigen::Vector2d project_normalized(const Eigen::Vector2d& xy) const;
  /// Camera-frame point (z > 0) → pixel.
  Eigen::Vector2d project(const Eigen::Vector3d& p_c) const;
  /// Pixel → normalized undistorted point by Gauss-Newton on distort(x) = x_d (≤ 20 steps).
  /// Returns false (and the last iterate) if it has not converged to 1e-10, or if the root is
  /// not the physical one: the distortion must not fold (det ∂x_d/∂x > 0) anywhere on the
  /// segment from the optical axis to it. Pixels beyond the fold of a barrel distortion (k1 < 0,
  /// past the largest distorted radius a ray reaches) have no physical preimage and return false.
  bool undistort(const Eigen::Vector2d& uv_px, Eigen::Vector2d& xy) const;

  /// A distortion-free camera of `width`×`height` px, focal `f_px`, principal point at the centre.
  static PinholeRadtanCamera ideal(int width, int height, double f_px);

  /// The camera of the images a calibrated camera delivers to the front end: a gray camera's
  /// own; for a polarization mosaic the half-resolution camera of the gray / DoP / AoP images
  /// (one pixel per 2×2 superpixel, centred on it: c' = (c + 0.5)/2 − 0.5, f' = f/2). The
  /// distortion coefficients act on normalized coordinates and stay. ConfigError as validate().
  static PinholeRadtanCamera of_front_end_images(const CameraCalib& calib);

  /// Throws ConfigError unless focal lengths are positive and the size is set.
  void validate() const;
  /// EuRoC sensor.yaml keys: resolution [w, h], intrinsics [fu, fv, cu, cv],
  /// distortion_coefficients [k1, k2, p1, p2]; camera_model / distortion_model checked if present.
  static PinholeRadtanCamera load(const ConfigReader& reader);
};

}  // namespace lpvimo

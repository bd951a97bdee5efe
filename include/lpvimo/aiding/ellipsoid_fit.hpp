// Hard- and soft-iron calibration from a rotation sequence (derivation in docs/factors.md §2).
// With m = S·B + h and |B| = F, the raw readings lie on the ellipsoid
//   (m − h)ᵀ·A·(m − h) = 1,  A = S⁻ᵀS⁻¹ / F².
// Algebraic least squares: the quadric a·x² + b·y² + c·z² + 2d·xy + 2e·xz + 2f·yz + 2g·x + 2h·y
// + 2i·z = 1 is linear in its 9 coefficients; its centre is the hard iron, its shape matrix the
// soft iron up to a rotation, fixed by choosing S symmetric positive definite.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace lpvimo {

struct EllipsoidFit {
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();   ///< h [µT]
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  ///< S, symmetric positive definite
  double field_uT = 0.0;     ///< F: given, or the geometric mean radius when not given [µT]
  double norm_rms_uT = 0.0;  ///< rms of |S⁻¹(m − h)| − F over the samples [µT]
  double norm_max_uT = 0.0;  ///< max of that deviation [µT]
  double condition = 0.0;    ///< condition number of the 9-parameter normal equations
  std::size_t samples = 0;   ///< readings used
};

/// Fits h and S to raw readings [µT]. `field_uT` > 0 fixes the scale (|B| = F); 0 keeps
/// det(S) = 1 and reports F. Throws InputError for fewer than 9 readings, a non-ellipsoid quadric
/// (readings too coplanar: rotate about more axes) or a degenerate sequence (condition of the
/// normalised normal equations above 10⁶).
EllipsoidFit fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_uT, double field_uT = 0.0);

}  // namespace lpvimo

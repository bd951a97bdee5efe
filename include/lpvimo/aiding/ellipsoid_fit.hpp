// Hard- and soft-iron calibration from a rotation sequence (derivation in docs/factors.md §2).
// With m = S·B + h and |B| = F, the raw readings lie on the ellipsoid
//   (m − h)ᵀ·A·(m − h) = 1,  A = S⁻ᵀS⁻¹ / F².
// Algebraic least squares: the quadric a·x² + b·y² + c·z² + 2d·xy + 2e·xz + 2f·yz + 2g·x + 2h·y
// + 2i·z = 1 is linear in its 9 coefficients; its centre is the hard iron, its shape matrix the
// soft iron up to a rotation, fixed by choosing S symmetric positive definite.
//
// Degeneracy (docs/factors.md §2). The condition number of the normal equations does not detect
// it: two full rotation circles in different planes (a level yaw spin plus one roll or pitch spin)
// lie on a whole family of quadrics, sphere + t·(plane₁·plane₂), and sensor noise lifts the
// smallest eigenvalue of the normal matrix (condition ~1/σ²), so the noisier the sensor the better
// conditioned the system looks, while t (and with it h, S) is fitted to the noise. Two rules, each
// independent of the noise level and of the sample count where the other is not:
//  - coverage: the fitted unit directions d = S⁻¹(m − h)/|S⁻¹(m − h)| must lie on no quadric but
//    the unit sphere (a property of the rotation sequence alone);
//  - precision: the hard iron's standard deviation from the fit's own residuals must stay below a
//    fraction of the field.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace lpvimo {

/// Smallest accepted direction coverage (EllipsoidFit::coverage). Directions over the whole sphere
/// give 0.1–0.13, three orthogonal rotation circles 0.009, two circles only the noise, ≈ 0.6·(σ/F)²
/// (2·10⁻⁶ for the RM3100's 0.1 µT at 53 µT). Derivation in ellipsoid_fit.cpp, docs/factors.md §2.
inline constexpr double kEllipsoidMinCoverage = 1e-3;
/// Largest accepted hard-iron standard deviation as a fraction of F: 0.5 % of 53 µT is 0.27 µT,
/// a heading error of 0.005/cos(I) rad = 0.6° at I = 60° dip (docs/factors.md §2).
inline constexpr double kEllipsoidMaxHardIronSigmaOfField = 0.005;

struct EllipsoidFit {
  Eigen::Vector3d hard_iron_uT = Eigen::Vector3d::Zero();   ///< h [µT]
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  ///< S, symmetric positive definite
  double field_uT = 0.0;     ///< F: given, or the geometric mean radius when not given [µT]
  double norm_rms_uT = 0.0;  ///< rms of |S⁻¹(m − h)| − F over the samples [µT]
  double norm_max_uT = 0.0;  ///< max of that deviation [µT]
  double condition = 0.0;    ///< condition number of the 9-parameter normal equations
  /// Standard deviation of h, √trace of its covariance propagated from the algebraic residuals [µT]
  double hard_iron_sigma_uT = 0.0;
  /// Second-smallest eigenvalue of the quadric moment matrix of the fitted unit directions: how far
  /// they are from lying on a quadric other than the unit sphere (≥ kEllipsoidMinCoverage)
  double coverage = 0.0;
  std::size_t samples = 0;  ///< readings used
};

/// Fits h and S to raw readings [µT]. `field_uT` > 0 fixes the scale (|B| = F); 0 keeps
/// det(S) = 1 and reports F. Throws InputError for fewer than 9 readings, numerically singular
/// normal equations (condition of the normalised normal matrix above 10⁶), a non-ellipsoid quadric
/// (readings too coplanar: rotate about more axes), a degenerate sequence (coverage below
/// kEllipsoidMinCoverage, e.g. only two rotation circles) or an imprecise hard iron (σ_h above
/// kEllipsoidMaxHardIronSigmaOfField·F: too few or too noisy readings).
EllipsoidFit fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_uT, double field_uT = 0.0);

}  // namespace lpvimo

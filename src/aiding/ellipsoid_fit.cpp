#include "lpvimo/aiding/ellipsoid_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

std::string vec_str(const Eigen::Vector3d& v) {
  return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) +
         ")";
}

std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace

EllipsoidFit fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_uT, double field_uT) {
  const std::size_t n = raw_uT.size();
  // A negative or NaN F meant "unknown"; one far from any planet's field (the Earth's is
  // 25-65 µT) scaled the fit into overflow or underflow, reported as degenerate data.
  if (!(field_uT == 0.0 || (field_uT >= 1e-3 && field_uT <= 1e4))) {
    throw InputError("fit_ellipsoid: field_uT must be 0 (unknown) or in [10^-3, 10^4] uT, got " +
                     message_number(field_uT));
  }
  if (n < 9) {
    throw InputError("fit_ellipsoid: " + std::to_string(n) + " readings, at least 9 needed");
  }
  // Centre and scale the data first: the normal equations of raw µT values (≈50) squared are
  // badly conditioned otherwise.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& m : raw_uT) mean += m;
  mean /= static_cast<double>(n);
  double scale = 0.0;
  for (const auto& m : raw_uT) scale += (m - mean).squaredNorm();
  scale = std::sqrt(scale / static_cast<double>(n));
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw InputError("fit_ellipsoid: the readings do not vary (or are not finite)");
  }
  Eigen::Matrix<double, 9, 9> N = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> rhs = Eigen::Matrix<double, 9, 1>::Zero();
  for (const auto& m : raw_uT) {
    const Eigen::Vector3d u = (m - mean) / scale;
    Eigen::Matrix<double, 9, 1> row;
    row << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2 * u.x() * u.y(), 2 * u.x() * u.z(),
        2 * u.y() * u.z(), 2 * u.x(), 2 * u.y(), 2 * u.z();
    N += row * row.transpose();
    rhs += row;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> es_n(N);
  const double lmin = es_n.eigenvalues()(0), lmax = es_n.eigenvalues()(8);
  EllipsoidFit fit;
  fit.samples = n;
  fit.condition = lmin > 0.0 ? lmax / lmin : INFINITY;
  // A numerical guard only: a well-spread rotation sequence gives a condition of ~10–100 after the
  // normalisation, a level yaw sweep (one circle) ~10⁹; above 10⁶ the solve and N⁻¹ below lose
  // more than 6 of 16 digits. It is not the degeneracy test: noise lifts the smallest eigenvalue
  // (condition ~1/σ²), so a degenerate sequence read by a noisy sensor passes it (the coverage and
  // hard-iron precision tests below catch it).
  constexpr double kMaxCondition = 1e6;
  if (!(lmin > 0.0) || fit.condition > kMaxCondition) {
    throw InputError("fit_ellipsoid: degenerate rotation sequence (condition " +
                     std::to_string(fit.condition) + "): rotate about all three axes");
  }
  const Eigen::Matrix<double, 9, 1> c = N.ldlt().solve(rhs);
  // Algebraic residual variance s² = ‖A·c − 1‖²/(n − 9) (rows of A as above), summed directly
  // rather than as n − cᵀ·rhs, which cancels for small residuals.
  double res2 = 0.0;
  for (const auto& m : raw_uT) {
    const Eigen::Vector3d u = (m - mean) / scale;
    Eigen::Matrix<double, 9, 1> row;
    row << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), 2 * u.x() * u.y(), 2 * u.x() * u.z(),
        2 * u.y() * u.z(), 2 * u.x(), 2 * u.y(), 2 * u.z();
    const double r = row.dot(c) - 1.0;
    res2 += r * r;
  }
  const double s2 = n > 9 ? res2 / static_cast<double>(n - 9) : 0.0;
  Eigen::Matrix3d M;
  M << c(0), c(3), c(4), c(3), c(1), c(5), c(4), c(5), c(2);
  const Eigen::Vector3d g(c(6), c(7), c(8));
  // uᵀMu + 2gᵀu = 1  ⇔  (u − u0)ᵀM(u − u0) = 1 + u0ᵀMu0 with u0 = −M⁻¹g.
  const Eigen::Vector3d u0 = -M.fullPivLu().solve(g);
  const double k = 1.0 + u0.dot(M * u0);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es_m(M / k);
  if (!(k > 0.0) || !(es_m.eigenvalues().minCoeff() > 0.0)) {
    throw InputError(
        "fit_ellipsoid: the fitted quadric is not an ellipsoid (readings too "
        "coplanar or too noisy)");
  }
  // In raw units: (m − h)ᵀ·A_1·(m − h) = 1 with A_1 = (M/k)/scale², h = mean + scale·u0.
  fit.hard_iron_uT = mean + scale * u0;
  // Hard-iron covariance. The least-squares covariance of c is s²·N⁻¹. From M·u0 = −g,
  // dM·u0 + M·du0 = −dg, so ∂u0/∂c_j = −M⁻¹(E_j·u0 + e_j) with E_j the symmetric unit pattern of
  // c_j in M (j < 6) and e_j its unit vector in g (j ≥ 6); Σ_h = scale²·J·s²N⁻¹·Jᵀ.
  // This covers few or noisy readings; it is not the degeneracy test: along a direction of c that
  // only noise constrains, the regressors and the residuals carry the same noise (errors in the
  // variables), the fitted c is off by O(1) there, not by O(1/√n), and s²N⁻¹ shrinks with n.
  const Eigen::Matrix3d M_inv = M.inverse();
  constexpr int kPattern[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  Eigen::Matrix<double, 3, 9> J;
  for (int j = 0; j < 9; ++j) {
    Eigen::Vector3d d_mu0_g = Eigen::Vector3d::Zero();  // E_j·u0 + e_j
    if (j < 6) {
      const int r = kPattern[j][0], q = kPattern[j][1];
      d_mu0_g(r) += u0(q);
      if (r != q) d_mu0_g(q) += u0(r);
    } else {
      d_mu0_g(j - 6) = 1.0;
    }
    J.col(j) = -M_inv * d_mu0_g;
  }
  const Eigen::Matrix<double, 9, 9> N_inv = N.ldlt().solve(Eigen::Matrix<double, 9, 9>::Identity());
  fit.hard_iron_sigma_uT =
      scale * std::sqrt(std::max(0.0, (J * (s2 * N_inv) * J.transpose()).trace()));
  const Eigen::Vector3d lam = es_m.eigenvalues() / (scale * scale);
  const Eigen::Matrix3d V = es_m.eigenvectors();
  // A_1 = S⁻ᵀS⁻¹/F² with S symmetric: S = F·A_1^(−1/2)/F² … i.e. S = V·diag(1/(F√λ))·Vᵀ.
  double F = field_uT;
  if (!(F > 0.0)) F = std::cbrt(1.0 / std::sqrt(lam.prod()));  // det(S) = 1
  fit.field_uT = F;
  fit.soft_iron = V * (1.0 / (F * lam.array().sqrt())).matrix().asDiagonal() * V.transpose();
  const Eigen::Matrix3d S_inv = fit.soft_iron.inverse();
  double sum2 = 0.0;
  for (const auto& m : raw_uT) {
    const double d = (S_inv * (m - fit.hard_iron_uT)).norm() - F;
    sum2 += d * d;
    fit.norm_max_uT = std::max(fit.norm_max_uT, std::abs(d));
  }
  fit.norm_rms_uT = std::sqrt(sum2 / static_cast<double>(n));
  // Direction coverage. With d = S⁻¹(m − h)/|S⁻¹(m − h)| on the unit sphere and
  // φ(d) = (x², y², z², √2·xy, √2·xz, √2·yz, x, y, z, 1) (the √2 make φ's quadratic part the
  // Frobenius embedding of d·dᵀ), a quadric q(d) = wᵀφ(d) with |w| = 1 has mean square
  // wᵀ·G·w over the readings, G = mean of φ·φᵀ. The sphere x² + y² + z² − 1 is an exact null
  // vector of G; if a second quadric q nearly vanishes on all directions as well, sphere + t·q
  // fits the readings nearly as well for any t, and the ellipsoid (h, S) is not determined: two
  // circles (q = plane₁·plane₂), one circle, directions bunched near one conic. So the second-
  // smallest eigenvalue of G measures how far the sequence is from degenerate. It is a property of
  // the rotations alone (d removes h, S and F) and does not depend on n; noise adds about
  // 0.6·(σ/F)² (2·10⁻⁶ for 0.1 µT at 53 µT: two circles read by the RM3100). Reference values:
  // 0.13 for directions uniform over the sphere, 0.10 for a roll/pitch/yaw grid, 0.009 for three
  // orthogonal circles, 0.004 / 9·10⁻⁴ / 2·10⁻⁴ for level yaw sweeps at tilts 0 and ±1.2 / ±1 /
  // ±0.8 rad. Along a weakly covered quadric the fit shifts by the errors-in-variables bias,
  // ∝ noise lift / coverage: at 0.1 µT noise |Δh| is 0.01–0.03 µT at 0.004, 0.02–0.06 µT at
  // 9·10⁻⁴, 0.16–0.42 µT at 2·10⁻⁴ (simulated, 600 readings). kEllipsoidMinCoverage = 10⁻³ keeps
  // that bias below ~0.05 µT and sits a factor 9 below the three circles. Noise alone reaches it
  // only at σ ≈ 0.04·F (2 µT at 53 µT); the rule assumes σ below that.
  Eigen::Matrix<double, 10, 10> G = Eigen::Matrix<double, 10, 10>::Zero();
  const double r2 = std::sqrt(2.0);
  for (const auto& m : raw_uT) {
    const Eigen::Vector3d d = (S_inv * (m - fit.hard_iron_uT)).normalized();
    Eigen::Matrix<double, 10, 1> phi;
    phi << d.x() * d.x(), d.y() * d.y(), d.z() * d.z(), r2 * d.x() * d.y(), r2 * d.x() * d.z(),
        r2 * d.y() * d.z(), d.x(), d.y(), d.z(), 1.0;
    G += phi * phi.transpose();
  }
  G /= static_cast<double>(n);
  fit.coverage = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 10, 10>>(G).eigenvalues()(1);
  if (!(fit.coverage >= kEllipsoidMinCoverage)) {
    throw InputError("fit_ellipsoid: degenerate rotation sequence (direction coverage " +
                     sci(fit.coverage) + " < " + sci(kEllipsoidMinCoverage) +
                     "; hard iron would be " + vec_str(fit.hard_iron_uT) +
                     " uT): the readings lie near a second quadric besides the sphere, e.g. two "
                     "rotation circles only (a yaw spin plus one roll or pitch spin); rotate "
                     "about a third axis or tilt while yawing");
  }
  const double max_sigma_h = kEllipsoidMaxHardIronSigmaOfField * F;
  if (!(fit.hard_iron_sigma_uT <= max_sigma_h)) {
    throw InputError(
        "fit_ellipsoid: hard iron too uncertain (sigma " + std::to_string(fit.hard_iron_sigma_uT) +
        " uT > " + std::to_string(max_sigma_h) + " uT = " + sci(kEllipsoidMaxHardIronSigmaOfField) +
        " of the field; residual rms " + std::to_string(fit.norm_rms_uT) + " uT over " +
        std::to_string(n) + " readings): record more readings or reduce the disturbances");
  }
  return fit;
}

}  // namespace lpvimo

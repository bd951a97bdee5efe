#include "lpvimo/aiding/ellipsoid_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

EllipsoidFit fit_ellipsoid(const std::vector<Eigen::Vector3d>& raw_uT, double field_uT) {
  const std::size_t n = raw_uT.size();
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
  // A well-spread rotation sequence gives a condition of ~10–100 after the normalisation; a
  // level yaw sweep (one circle) gives ~10⁹. 10⁶ separates them with a wide margin.
  constexpr double kMaxCondition = 1e6;
  if (!(lmin > 0.0) || fit.condition > kMaxCondition) {
    throw InputError("fit_ellipsoid: degenerate rotation sequence (condition " +
                     std::to_string(fit.condition) + "): rotate about all three axes");
  }
  const Eigen::Matrix<double, 9, 1> c = N.ldlt().solve(rhs);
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
  return fit;
}

}  // namespace lpvimo

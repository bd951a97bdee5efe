#include "lpvimo/lidar/degeneracy.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>

#include "config_check.hpp"

namespace lpvimo {

DegeneracyConfig DegeneracyConfig::load(const ConfigReader& reader) {
  DegeneracyConfig c;
  reader.get("min_normalized_eigenvalue", c.min_normalized_eigenvalue);
  reader.get("min_information_ratio", c.min_information_ratio);
  detail::validate_loaded(reader, c);
  return c;
}

void DegeneracyConfig::validate() const {
  if (!(min_normalized_eigenvalue > 0.0)) {
    throw ConfigError("min_normalized_eigenvalue must be > 0");
  }
  if (!(min_information_ratio >= 0.0)) throw ConfigError("min_information_ratio must be >= 0");
}

namespace {

// S maps the scaled tangent ε = [δp, ℓ·δθ] (both in metres) to δ = [δp, δθ]: δ = S·ε.
Vector6d scaling_diagonal(double length_scale_m) {
  Vector6d s;
  s << 1.0, 1.0, 1.0, Eigen::Vector3d::Constant(1.0 / length_scale_m);
  return s;
}

}  // namespace

DegeneracyAnalysis analyze_degeneracy(const Matrix6d& H, double weight_sum, double length_scale_m,
                                      const DegeneracyConfig& config,
                                      const SpuriousInformation& spurious) {
  DegeneracyAnalysis a;
  a.length_scale_m = length_scale_m > 1e-3 ? length_scale_m : 1.0;
  const Vector6d s = scaling_diagonal(a.length_scale_m);
  // Ĥ = Sᵀ·H·S / Σw: one well-placed plane correspondence contributes a unit normal's outer
  // product to the translation block (trace 1) and about as much, in metres, to the rotation
  // block, so Ĥ's eigenvalues are fractions of "one correspondence's worth" of information and
  // do not grow with the number of correspondences.
  const Matrix6d H_hat = s.asDiagonal() * H * s.asDiagonal() / std::max(weight_sum, 1e-12);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H_hat);
  a.normalized_eigenvalues = eig.eigenvalues();
  const Matrix6d U = eig.eigenvectors();
  if (spurious) {
    // The eigenvectors back in the tangent δ = S·ε; both parts of the ratio are quadratic in v.
    const Matrix6d V = s.asDiagonal() * U;
    const Vector6d noise = spurious(V);
    for (int i = 0; i < 6; ++i) {
      const double info = V.col(i).dot(H * V.col(i));
      a.information_ratio[i] =
          noise[i] > 0.0 ? info / noise[i] : std::numeric_limits<double>::infinity();
    }
  }
  Matrix6d P_eps = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const double lambda = std::max(a.normalized_eigenvalues[i], 0.0);
    // The worse of the two rules decides, and scales the information continuously to the
    // threshold (no jump when a direction crosses it).
    const double ratio = std::min(lambda / config.min_normalized_eigenvalue,
                                  config.min_information_ratio > 0.0
                                      ? a.information_ratio[i] / config.min_information_ratio
                                      : std::numeric_limits<double>::infinity());
    a.degenerate[i] = ratio < 1.0;
    if (a.degenerate[i]) {
      ++a.num_degenerate;
      a.information_scale[i] = ratio * ratio;
    } else {
      P_eps += U.col(i) * U.col(i).transpose();
    }
    a.directions.col(i) = (s.asDiagonal() * U.col(i)).normalized();
  }
  // Solution remapping in δ coordinates: δ' = S·P_ε·S⁻¹·δ.
  a.projector = s.asDiagonal() * P_eps * s.cwiseInverse().asDiagonal();
  a.eigenvectors_scaled = U;
  return a;
}

Matrix6d reduce_information(const Matrix6d& information, const DegeneracyAnalysis& analysis) {
  // With Sᵀ·I·S = U·D·Uᵀ, the reduced information is S⁻ᵀ·U·(scale·D)·Uᵀ·S⁻¹ = M·I·Mᵀ with
  // M = S⁻ᵀ·U·√scale·Uᵀ·Sᵀ.
  const Vector6d s = scaling_diagonal(analysis.length_scale_m);
  const Matrix6d& U = analysis.eigenvectors_scaled;
  const Matrix6d M = s.cwiseInverse().asDiagonal() * U *
                     analysis.information_scale.cwiseSqrt().asDiagonal() * U.transpose() *
                     s.asDiagonal();
  const Matrix6d reduced = M * information * M.transpose();
  return 0.5 * (reduced + reduced.transpose());
}

}  // namespace lpvimo

// Degeneracy of a registration from its Gauss-Newton Hessian (after Zhang, Kaess & Singh,
// "On degeneracy of optimization-based state estimation problems", ICRA 2016), with a threshold
// that does not grow with the number of correspondences. See docs/lidar.md for the rule.
#pragma once

#include <array>
#include <functional>
#include <limits>

#include "lpvimo/core/se3.hpp"

namespace lpvimo {

class ConfigReader;

/// Degeneracy rule settings.
struct DegeneracyConfig {
  /// A direction is degenerate when its normalized eigenvalue (information per unit-weight
  /// correspondence, rotation scaled by the scene's length scale) is below this.
  double min_normalized_eigenvalue = 1e-4;
  /// A direction is also degenerate when its information is less than this many times the
  /// information that the noise of the map's local plane / line fits alone would fake along it
  /// (DegeneracyAnalysis::information_ratio). Many planes whose fitted normals are tilted by
  /// noise towards a corridor's axis add up to a sizeable but spurious eigenvalue; a pole or a
  /// box face seen by a few points gives a small but real one.
  double min_information_ratio = 3.0;

  /// Reads the keys above (all optional); throws ConfigError on bad values.
  static DegeneracyConfig load(const ConfigReader& reader);
  /// Throws ConfigError when a value is out of range.
  void validate() const;
};

/// The eigen-analysis of one registration Hessian.
struct DegeneracyAnalysis {
  /// Eigenvalues of the normalized Hessian Ĥ = S·H·S / Σw (ascending, dimensionless).
  Vector6d normalized_eigenvalues = Vector6d::Zero();
  /// Per eigenvector v: vᵀ·H·v over the part of it the fit noise could account for (≈ 1 for a
  /// spurious direction; infinite without a SpuriousInformation).
  Vector6d information_ratio = Vector6d::Constant(std::numeric_limits<double>::infinity());
  /// Column i: unit direction in the [δp, δθ] tangent (unscaled) of eigenvalue i.
  Matrix6d directions = Matrix6d::Identity();
  std::array<bool, 6> degenerate{};  ///< per eigenvalue, true = degenerate direction
  int num_degenerate = 0;            ///< count of degenerate directions
  /// Maps a tangent step onto the well-constrained subspace (solution remapping): degenerate
  /// components are removed. Identity when nothing is degenerate.
  Matrix6d projector = Matrix6d::Identity();
  /// Scales the information along each eigenvector: 1 for constrained directions,
  /// (λ̂ / threshold)² < 1 for degenerate ones.
  Vector6d information_scale = Vector6d::Ones();
  double length_scale_m = 1.0;  ///< ℓ used to scale the rotation block [m]
  /// Eigenvectors of Ĥ in the scaled tangent [δp, ℓ·δθ] (columns, ascending eigenvalues).
  Matrix6d eigenvectors_scaled = Matrix6d::Identity();
};

/// For each column v of `directions` (tangent [δp, δθ] vectors), the part of vᵀ·H·v that the
/// noise of the map's local fits could account for (same units as H).
using SpuriousInformation = std::function<Vector6d(const Matrix6d& directions)>;

/// Analyses `H` (the unit-noise Hessian Σ wᵢ Jᵢᵀ Jᵢ in [δp, δθ] order), the sum of weights
/// `weight_sum` = Σ wᵢ and the length scale `length_scale_m` (RMS distance of the matched points
/// from the sensor: a rotation δθ moves such a point by about ℓ·δθ). With `spurious` the
/// information-ratio rule applies as well.
DegeneracyAnalysis analyze_degeneracy(const Matrix6d& H, double weight_sum, double length_scale_m,
                                      const DegeneracyConfig& config,
                                      const SpuriousInformation& spurious = nullptr);

/// The information matrix of the analysis applied to `information` (same eigenbasis as H up to
/// a scalar): Λ' = Λ·information_scale, reassembled in the [δp, δθ] tangent.
Matrix6d reduce_information(const Matrix6d& information, const DegeneracyAnalysis& analysis);

}  // namespace lpvimo

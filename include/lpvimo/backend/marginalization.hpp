// Marginalization of parameter blocks into a Gaussian prior by Schur complement.
//
// All factors that touch the blocks to drop are linearized at the current estimate x̄ in the
// tangent space (right perturbation, docs/conventions.md): r_k(x̄ ⊞ δ) ≈ r_k + J_k·δ. With
// H = Σ J_kᵀJ_k and g = Σ J_kᵀr_k, ordered [dropped m | kept k]:
//   H* = H_kk − H_km·H_mm⁻¹·H_mk,      g* = g_k − H_km·H_mm⁻¹·g_m,
// and ½‖r‖² over the dropped variables, minimised out, equals ½δᵀH*δ + g*ᵀδ + const in the kept
// ones. The prior factor realises it as a residual r(x) = r₀ + J·(x ⊟ x̄) with
// JᵀJ = H*, Jᵀr₀ = g*: from the eigen-decomposition H* = V·S·Vᵀ (eigenvalues below a relative
// threshold dropped), J = S^½·Vᵀ and r₀ = S^-½·Vᵀ·g*.
//
// Consistency: the prior's Jacobian J is frozen at x̄ (the linearization point of the kept
// blocks at the time of marginalization, first-estimate style); only x ⊟ x̄ moves. Other
// factors on those blocks are still relinearized at each iteration; the usual sliding-window
// compromise (VINS-Mono, OKVIS), documented in docs/backend.md.
//
// Robust losses are applied as in iteratively reweighted least squares: residual and Jacobian
// of a factor are scaled by √ρ'(‖r‖²) before accumulation.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "lpvimo/backend/factor.hpp"

namespace lpvimo {

/// The linear Gaussian prior left by a marginalization, on the kept blocks.
struct MarginalizationPrior {
  std::vector<ParameterBlock> blocks;          ///< kept blocks, in the order of J's columns
  std::vector<Eigen::VectorXd> linearization;  ///< x̄ of each kept block (ambient values)
  Eigen::MatrixXd J;                           ///< sqrt information, rank × Σ tangent sizes
  Eigen::VectorXd r0;                          ///< residual at x̄
  Eigen::MatrixXd H;                           ///< H* (information on the kept tangent)
  Eigen::VectorXd g;                           ///< g* (gradient at x̄)

  /// A ceres::CostFunction evaluating r₀ + J·(x ⊟ x̄) for AddResidualBlock(cost, nullptr,
  /// block pointers in `blocks` order).
  std::shared_ptr<ceres::CostFunction> make_cost() const;
  /// The factor record of make_cost() on `blocks`.
  Factor make_factor() const;
};

/// The Gauss-Newton system ½δᵀHδ + gᵀδ of a set of factors over blocks in a given column order.
struct LinearSystem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  std::vector<int> offsets;  ///< first column of each block of `order`
};

/// Linearizes `factors` (every block they read must be in `order`) at the current values.
LinearSystem build_linear_system(const std::vector<const Factor*>& factors,
                                 const std::vector<ParameterBlock>& order);

/// Schur complement of the first `n_drop` columns: (H*, g*) on the rest. H_mm is
/// pseudo-inverted through its eigen-decomposition (eigenvalues ≤ rank_threshold·max dropped).
void schur_complement(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int n_drop,
                      double rank_threshold, Eigen::MatrixXd* H_star, Eigen::VectorXd* g_star);

/// Marginalizes `drop` out of `factors`. `blocks` must describe every block that any factor
/// reads. Factors that touch no dropped block are ignored (they stay in the problem). Blocks
/// only connected to dropped ones through these factors become the kept blocks of the prior.
/// `rank_threshold` is relative to the largest eigenvalue of H*. When nothing kept is connected
/// to the dropped blocks, the prior is empty (no blocks, 0×0 J and H).
MarginalizationPrior marginalize(const std::vector<Factor>& factors,
                                 const std::vector<ParameterBlock>& blocks,
                                 const std::vector<double*>& drop, double rank_threshold = 1e-12);

/// As above, and every factor of `carried` (the previous prior) is folded in, linearized at the
/// current values after `factors`, whether or not it touches a dropped block: its information
/// moves into the new prior instead of being left out of both (the caller replaces the old
/// prior by the new one).
MarginalizationPrior marginalize(const std::vector<Factor>& factors,
                                 const std::vector<Factor>& carried,
                                 const std::vector<ParameterBlock>& blocks,
                                 const std::vector<double*>& drop, double rank_threshold = 1e-12);

}  // namespace lpvimo

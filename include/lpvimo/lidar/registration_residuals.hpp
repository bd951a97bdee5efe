// The two scan-to-map residuals and their Jacobians with respect to the pose T_m_l, perturbed
// as in docs/conventions.md: T ⊞ δ = (t + δp, R·Exp(δθ)), δ = [δp, δθ].
//
// With q = R·p + t the scan point p (frame l) moved into the map frame m:
//   ∂q/∂δp = I,   ∂q/∂δθ = ∂(R·Exp(δθ)·p)/∂δθ = R·∂((I + [δθ]×)·p)/∂δθ = −R·[p]×.
#pragma once

#include <Eigen/Core>

#include "lpvimo/core/se3.hpp"

namespace lpvimo {

/// Point-to-plane: signed distance of q to the map plane {x : n·x + d = 0} (|n| = 1),
///   r = n·(R·p + t) + d,   ∂r/∂δp = nᵀ,   ∂r/∂δθ = −nᵀ·R·[p]×.
struct PointToPlaneResidual {
  Eigen::Vector3d p_l;  ///< scan point in the LiDAR frame [m]
  Eigen::Vector3d n_m;  ///< unit plane normal in the map frame
  double d_m = 0.0;     ///< plane offset [m]

  /// Residual [m]; fills the 1×6 Jacobian [∂r/∂δp, ∂r/∂δθ] when `J` is given.
  double evaluate(const SE3& T_m_l, Eigen::Matrix<double, 1, 6>* J = nullptr) const;
};

/// Point-to-line: the component of q − a orthogonal to the map line through a with unit
/// direction u, r = (I − u·uᵀ)·(R·p + t − a) (a 3-vector of rank 2; |r| is the distance).
///   ∂r/∂δp = (I − u·uᵀ),   ∂r/∂δθ = −(I − u·uᵀ)·R·[p]×.
struct PointToLineResidual {
  Eigen::Vector3d p_l;  ///< scan point in the LiDAR frame [m]
  Eigen::Vector3d a_m;  ///< a point on the line in the map frame [m]
  Eigen::Vector3d u_m;  ///< unit line direction in the map frame

  /// Residual [m]; fills the 3×6 Jacobian when `J` is given.
  Eigen::Vector3d evaluate(const SE3& T_m_l, Eigen::Matrix<double, 3, 6>* J = nullptr) const;
};

}  // namespace lpvimo

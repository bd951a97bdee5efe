// Prior on a pose block: r = W·[p − p̄; Log(R̄ᵀR)] with W a 6×6 square-root information
// ([translation, rotation] order). Derivation, with the right perturbation R ⊞ δθ = R·Exp(δθ):
//   ∂r_p/∂δp = I,  ∂Log(R̄ᵀ·R·Exp(δθ))/∂δθ = J_r⁻¹(Log(R̄ᵀR)),  cross terms 0.
// Used for the gauge of the first keyframe and for absolute pose measurements (LiDAR
// registration against the local map).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "lpvimo/core/se3.hpp"

namespace ceres {
class CostFunction;
}

namespace lpvimo {

/// A 6-residual cost on one PoseManifold block (7 doubles).
std::shared_ptr<ceres::CostFunction> make_pose_prior_factor(const SE3& T_prior,
                                                            const Matrix6d& sqrt_information);

/// W with WᵀW = information: upper-triangular (Cholesky) when it is positive definite, else
/// √Λ·Vᵀ of its spectrum with negative eigenvalues clamped to 0.
Matrix6d sqrt_information_from(const Matrix6d& information);

}  // namespace lpvimo

#include "lpvimo/backend/pose_prior_factor.hpp"

#include <ceres/sized_cost_function.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

class PosePriorFactor final : public ceres::SizedCostFunction<6, 7> {
 public:
  PosePriorFactor(const SE3& T, const Matrix6d& W) : T_(T), W_(W) {}

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> p(x[0]);
    const Eigen::Map<const Eigen::Quaterniond> q(x[0] + 3);
    Vector6d e;
    e.head<3>() = p - T_.translation();
    e.tail<3>() = quat_log(T_.quaternion().conjugate() * q);
    Eigen::Map<Vector6d> r(residuals);
    r = W_ * e;
    if (jacobians && jacobians[0]) {
      Matrix6d J_tangent = Matrix6d::Identity();
      J_tangent.bottomRightCorner<3, 3>() = so3_right_jacobian_inv(e.tail<3>());
      // Ceres multiplies by PlusJacobian(x); MinusJacobian(x) is its left inverse.
      Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
      PoseManifold().MinusJacobian(x[0], minus.data());
      Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobians[0]);
      J = W_ * J_tangent * minus;
    }
    return true;
  }

 private:
  SE3 T_;
  Matrix6d W_;
};

}  // namespace

std::shared_ptr<ceres::CostFunction> make_pose_prior_factor(const SE3& T_prior,
                                                            const Matrix6d& sqrt_information) {
  return std::make_shared<PosePriorFactor>(T_prior, sqrt_information);
}

Matrix6d sqrt_information_from(const Matrix6d& information) {
  const Matrix6d I = 0.5 * (information + information.transpose());
  Eigen::LLT<Matrix6d> llt(I);
  if (llt.info() == Eigen::Success) return llt.matrixU();
  // Not positive definite (e.g. a degenerate direction with zero information): W = √Λ·Vᵀ from
  // the clamped spectrum (neither triangular nor symmetric; WᵀW = V·Λ·Vᵀ is what matters).
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(I);
  const Vector6d s = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return s.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace lpvimo

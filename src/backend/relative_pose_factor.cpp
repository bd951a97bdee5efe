#include "lpvimo/backend/relative_pose_factor.hpp"

#include <ceres/sized_cost_function.h>

#include <cmath>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

class RelativePoseFactor final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  RelativePoseFactor(const SE3& T_i_j, double sigma_p, double sigma_theta)
      : R_ij_(T_i_j.rotation()), p_ij_(T_i_j.translation()) {
    w_ << Eigen::Vector3d::Constant(1.0 / sigma_p), Eigen::Vector3d::Constant(1.0 / sigma_theta);
  }

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> p_i(x[0]), p_j(x[1]);
    const Eigen::Matrix3d R_i = Eigen::Map<const Eigen::Quaterniond>(x[0] + 3).toRotationMatrix();
    const Eigen::Matrix3d R_j = Eigen::Map<const Eigen::Quaterniond>(x[1] + 3).toRotationMatrix();
    const Eigen::Vector3d d_i = R_i.transpose() * (p_j - p_i);
    const Eigen::Vector3d r_theta = so3_log(R_ij_.transpose() * R_i.transpose() * R_j);
    Eigen::Map<Vector6d> r(residuals);
    r << d_i - p_ij_, r_theta;
    r = w_.asDiagonal() * r;
    if (!jacobians) return true;
    const Eigen::Matrix3d Jr_inv = so3_right_jacobian_inv(r_theta);
    for (int k = 0; k < 2; ++k) {
      if (!jacobians[k]) continue;
      Matrix6d J_tangent = Matrix6d::Zero();
      if (k == 0) {
        J_tangent.topLeftCorner<3, 3>() = -R_i.transpose();
        J_tangent.topRightCorner<3, 3>() = skew(d_i);
        J_tangent.bottomRightCorner<3, 3>() = -Jr_inv * R_j.transpose() * R_i;
      } else {
        J_tangent.topLeftCorner<3, 3>() = R_i.transpose();
        J_tangent.bottomRightCorner<3, 3>() = Jr_inv;
      }
      // Ceres multiplies by PlusJacobian(x); MinusJacobian(x) is its left inverse.
      Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
      PoseManifold().MinusJacobian(x[k], minus.data());
      Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobians[k]);
      J = w_.asDiagonal() * J_tangent * minus;
    }
    return true;
  }

 private:
  Eigen::Matrix3d R_ij_;
  Eigen::Vector3d p_ij_;
  Vector6d w_;
};

}  // namespace

std::shared_ptr<ceres::CostFunction> make_relative_pose_factor(const SE3& T_i_j, double sigma_p,
                                                               double sigma_theta) {
  if (!(sigma_p > 0.0) || !(sigma_theta > 0.0) || !std::isfinite(sigma_p) ||
      !std::isfinite(sigma_theta)) {
    throw InputError("make_relative_pose_factor: sigmas must be positive and finite");
  }
  return std::make_shared<RelativePoseFactor>(T_i_j, sigma_p, sigma_theta);
}

}  // namespace lpvimo

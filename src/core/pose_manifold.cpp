#include "lpvimo/core/pose_manifold.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {
using Mat43RowMajor = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>;

// d(q ⊗ Exp(δθ))/dδθ at δθ = 0, in Eigen's (x, y, z, w) storage order: ½·Q(q)·[I; 0] where Q(q)
// is the left-multiplication matrix of q.
Mat43RowMajor quaternion_plus_jacobian(const Eigen::Quaterniond& q) {
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  Mat43RowMajor J;
  J << w, -z, y,   //
      z, w, -x,    //
      -y, x, w,    //
      -x, -y, -z;  //
  return 0.5 * J;
}
}  // namespace

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<const Eigen::Vector3d> p(x);
  Eigen::Map<const Eigen::Quaterniond> q(x + 3);
  Eigen::Map<const Eigen::Vector3d> dp(delta);
  Eigen::Map<const Eigen::Vector3d> dtheta(delta + 3);
  Eigen::Map<Eigen::Vector3d> p_out(x_plus_delta);
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta + 3);
  p_out = p + dp;
  q_out = (q * quat_exp(dtheta)).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>().setIdentity();
  J.bottomRightCorner<4, 3>() =
      quaternion_plus_jacobian(Eigen::Quaterniond(x[6], x[3], x[4], x[5]));
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<const Eigen::Vector3d> py(y), px(x);
  Eigen::Map<const Eigen::Quaterniond> qy(y + 3), qx(x + 3);
  Eigen::Map<Eigen::Vector3d> dp(y_minus_x);
  Eigen::Map<Eigen::Vector3d> dtheta(y_minus_x + 3);
  dp = py - px;
  dtheta = quat_log(qx.conjugate() * qy);
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  // At y = x, d Log(q_x⁻¹ ⊗ q_y)/dq_y is the pseudo-inverse of the Plus Jacobian: for unit q,
  // Jᵀ·J = ¼·I, so the pseudo-inverse is 4·Jᵀ.
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>().setIdentity();
  J.bottomRightCorner<3, 4>() =
      4.0 * quaternion_plus_jacobian(Eigen::Quaterniond(x[6], x[3], x[4], x[5])).transpose();
  return true;
}

}  // namespace lpvimo

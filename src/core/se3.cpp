#include "lpvimo/core/se3.hpp"

#include "lpvimo/core/so3.hpp"

namespace lpvimo {

SE3::SE3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : q_(q.normalized()), t_(t) {}

SE3::SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t)
    : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}

SE3 SE3::from_matrix(const Eigen::Matrix4d& m) {
  return SE3(orthonormalize(m.topLeftCorner<3, 3>()), m.topRightCorner<3, 1>());
}

SE3 SE3::exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return SE3(quat_exp(phi), so3_left_jacobian(phi) * rho);
}

Vector6d SE3::log() const {
  const Eigen::Vector3d phi = quat_log(q_);
  Vector6d xi;
  xi << so3_left_jacobian_inv(phi) * t_, phi;
  return xi;
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation();
  m.topRightCorner<3, 1>() = t_;
  return m;
}

SE3 SE3::inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return SE3(qi, -(qi * t_));
}

SE3 SE3::operator*(const SE3& other) const { return SE3(q_ * other.q_, q_ * other.t_ + t_); }

Matrix6d SE3::adjoint() const {
  // For ξ = [ρ, φ]: Ad = [[R, [t]×·R], [0, R]].
  const Eigen::Matrix3d R = rotation();
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = R;
  ad.topRightCorner<3, 3>() = skew(t_) * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

}  // namespace lpvimo

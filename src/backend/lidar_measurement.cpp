#include "lpvimo/backend/lidar_measurement.hpp"

#include "lpvimo/core/so3.hpp"

namespace lpvimo {

Matrix6d lidar_from_body_tangent(const SE3& T_w_l, const SE3& T_b_l) {
  const SE3 T_l_b = T_b_l.inverse();
  const Eigen::Matrix3d R_l_b = T_l_b.rotation();
  Matrix6d A = Matrix6d::Identity();
  A.topRightCorner<3, 3>() = T_w_l.rotation() * skew(T_l_b.translation()) * R_l_b;
  A.bottomRightCorner<3, 3>() = R_l_b;
  return A;
}

BodyPoseMeasurement body_pose_from_lidar(const SE3& T_w_l, const Matrix6d& information_l,
                                         const SE3& T_b_l) {
  BodyPoseMeasurement m;
  m.T_w_b = T_w_l * T_b_l.inverse();
  const Matrix6d A = lidar_from_body_tangent(T_w_l, T_b_l);
  m.information = A.transpose() * information_l * A;
  m.information = 0.5 * (m.information + m.information.transpose());
  return m;
}

}  // namespace lpvimo

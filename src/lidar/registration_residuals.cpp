#include "lpvimo/lidar/registration_residuals.hpp"

#include "lpvimo/core/so3.hpp"

namespace lpvimo {

double PointToPlaneResidual::evaluate(const SE3& T_m_l, Eigen::Matrix<double, 1, 6>* J) const {
  const Eigen::Matrix3d R = T_m_l.rotation();
  const Eigen::Vector3d q = R * p_l + T_m_l.translation();
  if (J) {
    // r = n·q + d; ∂q/∂[δp, δθ] = [I, −R·[p]×] (see the header).
    J->leftCols<3>() = n_m.transpose();
    J->rightCols<3>() = -n_m.transpose() * R * skew(p_l);
  }
  return n_m.dot(q) + d_m;
}

Eigen::Vector3d PointToLineResidual::evaluate(const SE3& T_m_l,
                                              Eigen::Matrix<double, 3, 6>* J) const {
  const Eigen::Matrix3d R = T_m_l.rotation();
  const Eigen::Vector3d q = R * p_l + T_m_l.translation();
  // P = I − u·uᵀ projects onto the plane orthogonal to the line; r = P·(q − a) is linear in q.
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u_m * u_m.transpose();
  if (J) {
    J->leftCols<3>() = P;
    J->rightCols<3>() = -P * R * skew(p_l);
  }
  return P * (q - a_m);
}

}  // namespace lpvimo

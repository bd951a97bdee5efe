#include "lpvimo/aiding/flow_model.hpp"

#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

// The sensor velocity v_s = R_b_sᵀ(Rᵀv + ω × p) and its Jacobians on δθ, v and b_g:
//   (R·Exp(δθ))ᵀv ≈ Rᵀv + [Rᵀv]×δθ,   (ω_m − b_g) × p = −[p]×(ω_m − b_g) ⇒ ∂/∂b_g = [p]×.
struct SensorVelocity {
  Eigen::Vector3d v_s;
  Eigen::Matrix3d d_theta, d_v, d_bg;
};

SensorVelocity sensor_velocity(const Eigen::Matrix3d& R_b_s, const Eigen::Vector3d& p_b_s,
                               const Eigen::Matrix3d& R_w_b, const Eigen::Vector3d& v_w,
                               const Eigen::Vector3d& omega_b) {
  SensorVelocity s;
  const Eigen::Vector3d v_b = R_w_b.transpose() * v_w;
  s.v_s = R_b_s.transpose() * (v_b + omega_b.cross(p_b_s));
  s.d_theta = R_b_s.transpose() * skew(v_b);
  s.d_v = R_b_s.transpose() * R_w_b.transpose();
  s.d_bg = R_b_s.transpose() * skew(p_b_s);
  return s;
}

}  // namespace

FlowMount FlowMount::from(const SE3& T_b_f, FlowViewAxis view) {
  FlowMount m;
  m.R_b_f = T_b_f.rotation();
  m.p_b_f = T_b_f.translation();
  // u = (x_f, −y_f, −z_f) when the sensor looks along +z_f: a rotation by π about x_f.
  const Eigen::Matrix3d R_f_u = view == FlowViewAxis::kMinusZ
                                    ? Eigen::Matrix3d::Identity()
                                    : Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix();
  m.R_b_u = m.R_b_f * R_f_u;
  return m;
}

FlowPrediction predict_flow_velocity(const FlowMount& mount, const Eigen::Matrix3d& R_w_b,
                                     const Eigen::Vector3d& v_w, const Eigen::Vector3d& omega_meas,
                                     const Eigen::Vector3d& b_g, double scale) {
  const SensorVelocity s = sensor_velocity(mount.R_b_f, mount.p_b_f, R_w_b, v_w, omega_meas - b_g);
  FlowPrediction p;
  p.z = scale * s.v_s.head<2>();
  p.d_pose.rightCols<3>() = scale * s.d_theta.topRows<2>();
  p.d_v = scale * s.d_v.topRows<2>();
  p.d_bg = scale * s.d_bg.topRows<2>();
  p.d_scale = s.v_s.head<2>();
  return p;
}

bool distance_to_ground(const FlowMount& mount, const Eigen::Vector3d& p_w_b,
                        const Eigen::Matrix3d& R_w_b, double ground_z, double& d_m,
                        Eigen::Matrix<double, 1, 6>* d_pose) {
  // h = p_z + ẑᵀR·p_b_f − g (sensor height), c = ẑᵀR·n_b with n_b = R_b_u·ẑ (up axis of u),
  // d = h / c.  ∂(R·Exp(δθ)·a)/∂δθ = −R[a]×.
  const Eigen::Vector3d n_b = mount.R_b_u.col(2);
  const double c = (R_w_b * n_b).z();
  if (!(c > 1e-3)) return false;
  const double h = p_w_b.z() + (R_w_b * mount.p_b_f).z() - ground_z;
  d_m = h / c;
  if (d_pose) {
    const Eigen::RowVector3d ez = Eigen::RowVector3d::UnitZ();
    const Eigen::RowVector3d dh_dtheta = -ez * R_w_b * skew(mount.p_b_f);
    const Eigen::RowVector3d dc_dtheta = -ez * R_w_b * skew(n_b);
    d_pose->setZero();
    (*d_pose)(0, 2) = 1.0 / c;
    d_pose->tail<3>() = dh_dtheta / c - h / (c * c) * dc_dtheta;
  }
  return true;
}

FlowPrediction predict_angular_flow(const FlowMount& mount, const Eigen::Matrix3d& R_w_b,
                                    const Eigen::Vector3d& v_w, const Eigen::Vector3d& omega_meas,
                                    const Eigen::Vector3d& b_g, double d_m, double scale,
                                    const Eigen::Matrix<double, 1, 6>* d_pose_of_d) {
  const Eigen::Vector3d omega_b = omega_meas - b_g;
  const SensorVelocity s = sensor_velocity(mount.R_b_u, mount.p_b_f, R_w_b, v_w, omega_b);
  const Eigen::Vector3d w_u = mount.R_b_u.transpose() * omega_b;
  // z = k·(P·v_u/d + Q·ω_u) with Q = [[0, −1, 0], [1, 0, 0]].
  Eigen::Matrix<double, 2, 3> Q;
  Q << 0, -1, 0, 1, 0, 0;
  const Eigen::Vector2d unscaled = s.v_s.head<2>() / d_m + Q * w_u;
  FlowPrediction p;
  p.z = scale * unscaled;
  p.d_scale = unscaled;
  p.d_pose.rightCols<3>() = (scale / d_m) * s.d_theta.topRows<2>();
  p.d_v = (scale / d_m) * s.d_v.topRows<2>();
  // ∂ω_u/∂b_g = −R_b_uᵀ.
  p.d_bg = (scale / d_m) * s.d_bg.topRows<2>() - scale * Q * mount.R_b_u.transpose();
  if (d_pose_of_d) {
    const Eigen::Vector2d dz_dd = -(scale / (d_m * d_m)) * s.v_s.head<2>();
    p.d_pose += dz_dd * (*d_pose_of_d);
  }
  return p;
}

}  // namespace lpvimo

#include "lpvimo/imu/preintegration_reference.hpp"

#include "lpvimo/core/so3.hpp"
#include "midpoint_step.hpp"

namespace lpvimo {

DensePreintegrationReference::DensePreintegrationReference(const PreintegrationParams& params,
                                                           const Eigen::Vector3d& acc_bias_lin,
                                                           const Eigen::Vector3d& gyro_bias_lin)
    : params_(params), acc_bias_lin_(acc_bias_lin), gyro_bias_lin_(gyro_bias_lin) {}

// The error e = [r_Δp, r_ΔR, r_Δv, r_b_a, r_b_g] of one midpoint step written out in full
// (docs/imu.md): with ā_k = ½(R_k + R_k+1)·â and r_ΔR_k+1 = dRᵀ·r_ΔR_k − J_r·δt·(δb_g + η_g),
//   r_Δv_k+1 = r_Δv_k − ½δt·[R_k·[â]×·r_ΔR_k + R_k+1·[â]×·r_ΔR_k+1] − ½δt·(R_k + R_k+1)·(δb_a +
//   η_a) r_Δp_k+1 = r_Δp_k + δt·r_Δv_k + ½δt·(r_Δv_k+1 − r_Δv_k)
void DensePreintegrationReference::add(const ImuSample& s) {
  if (!has_previous_) {
    previous_ = s;
    has_previous_ = true;
    return;
  }
  const imu_detail::MidpointStep st =
      imu_detail::midpoint_step(previous_, s, acc_bias_lin_, gyro_bias_lin_,
                                Eigen::Vector3d::Zero(), delta_q_, delta_v_, delta_p_);
  previous_ = s;
  const double dt = st.dt_s;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Jr = so3_right_jacobian(st.gyro_hat * dt);
  const Eigen::Matrix3d A_hat = skew(st.acc_hat);

  // Rotation row, then velocity from it, then position from velocity.
  Matrix15d F = Matrix15d::Zero();
  Eigen::Matrix<double, 15, 12> G = Eigen::Matrix<double, 15, 12>::Zero();
  F.block<3, 3>(3, 3) = st.dR.transpose();
  F.block<3, 3>(3, 12) = -Jr * dt;
  G.block<3, 3>(3, 3) = -Jr * dt;
  const Eigen::Matrix<double, 3, 15> F_theta1 = F.middleRows<3>(3);
  const Eigen::Matrix<double, 3, 12> G_theta1 = G.middleRows<3>(3);
  Eigen::Matrix<double, 3, 15> F_theta0 = Eigen::Matrix<double, 3, 15>::Zero();
  F_theta0.middleCols<3>(3) = I;
  F.middleRows<3>(6) = -0.5 * dt * (st.R0 * A_hat * F_theta0 + st.R1 * A_hat * F_theta1);
  F.block<3, 3>(6, 6) += I;
  F.block<3, 3>(6, 9) += -0.5 * dt * (st.R0 + st.R1);
  G.middleRows<3>(6) = -0.5 * dt * st.R1 * A_hat * G_theta1;
  G.block<3, 3>(6, 0) += -0.5 * dt * (st.R0 + st.R1);
  Eigen::Matrix<double, 3, 15> F_v0 = Eigen::Matrix<double, 3, 15>::Zero();
  F_v0.middleCols<3>(6) = I;
  Eigen::Matrix<double, 3, 15> F_p0 = Eigen::Matrix<double, 3, 15>::Zero();
  F_p0.middleCols<3>(0) = I;
  F.middleRows<3>(0) = F_p0 + dt * F_v0 + 0.5 * dt * (F.middleRows<3>(6) - F_v0);
  G.middleRows<3>(0) = 0.5 * dt * G.middleRows<3>(6);
  F.block<6, 6>(9, 9).setIdentity();
  G.block<6, 6>(9, 6).setIdentity();

  Eigen::Matrix<double, 12, 1> q;
  const ImuNoiseParams& n = params_.noise;
  q << Eigen::Vector3d::Constant(n.acc_noise_density * n.acc_noise_density / dt),
      Eigen::Vector3d::Constant(n.gyro_noise_density * n.gyro_noise_density / dt),
      Eigen::Vector3d::Constant(n.acc_bias_random_walk * n.acc_bias_random_walk * dt),
      Eigen::Vector3d::Constant(n.gyro_bias_random_walk * n.gyro_bias_random_walk * dt);
  covariance_ = F * covariance_ * F.transpose() + G * q.asDiagonal() * G.transpose();
  transition_ = F * transition_;
}

ImuDeltas DensePreintegrationReference::deltas() const {
  ImuDeltas d;
  d.R = delta_q_.toRotationMatrix();
  d.v = delta_v_;
  d.p = delta_p_;
  return d;
}

}  // namespace lpvimo

// The midpoint mean step shared by the preintegration, its dense reference and the IMU-rate
// propagation (internal header). Inputs over one step [t_k, t_k+1] are the averages of the two
// end samples, bias-corrected: â = ½(a_k + a_k+1) − b_a, ω̂ = ½(ω_k + ω_k+1) − b_g. Then
//   R_k+1 = R_k·Exp(ω̂·δt),  ā = ½(R_k + R_k+1)·â + g,
//   p_k+1 = p_k + v_k·δt + ½·ā·δt²,  v_k+1 = v_k + ā·δt,
// which is second-order accurate. g = 0 for preintegration (gravity enters in the factor).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/imu/imu_sample.hpp"

namespace lpvimo::imu_detail {

/// Rotations of one step, kept for the covariance propagation.
struct MidpointStep {
  double dt_s;
  Eigen::Vector3d acc_hat;   ///< â [m/s²]
  Eigen::Vector3d gyro_hat;  ///< ω̂ [rad/s]
  Eigen::Matrix3d R0, R1;    ///< R_k, R_k+1
  Eigen::Matrix3d dR;        ///< Exp(ω̂·δt)
};

inline MidpointStep midpoint_step(const ImuSample& s0, const ImuSample& s1,
                                  const Eigen::Vector3d& acc_bias, const Eigen::Vector3d& gyro_bias,
                                  const Eigen::Vector3d& g, Eigen::Quaterniond& q,
                                  Eigen::Vector3d& v, Eigen::Vector3d& p) {
  MidpointStep st;
  st.dt_s = ns_to_s(s1.t_ns - s0.t_ns);
  st.acc_hat = 0.5 * (s0.acc_mps2 + s1.acc_mps2) - acc_bias;
  st.gyro_hat = 0.5 * (s0.gyro_radps + s1.gyro_radps) - gyro_bias;
  const Eigen::Quaterniond dq = quat_exp(st.gyro_hat * st.dt_s);
  st.R0 = q.toRotationMatrix();
  q = (q * dq).normalized();
  st.R1 = q.toRotationMatrix();
  st.dR = dq.toRotationMatrix();
  const Eigen::Vector3d a = 0.5 * (st.R0 + st.R1) * st.acc_hat + g;
  p += v * st.dt_s + 0.5 * st.dt_s * st.dt_s * a;
  v += a * st.dt_s;
  return st;
}

}  // namespace lpvimo::imu_detail

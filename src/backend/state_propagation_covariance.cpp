#include "lpvimo/backend/state_propagation_covariance.hpp"

#include "lpvimo/core/so3.hpp"

namespace lpvimo {

Matrix15d prediction_jacobian(const NavState& state_i, const ImuPreintegration& pim) {
  const ImuDeltas d = pim.corrected_deltas(state_i.b_a, state_i.b_g);
  const Matrix96d& Jb = pim.bias_jacobian();
  const Eigen::Matrix3d R_i = state_i.R_w_b();
  const double T = pim.dt_s();
  Matrix15d F = Matrix15d::Identity();
  // Rows/cols: p 0, θ 3, v 6, b_a 9, b_g 12. Bias Jacobian rows: Δp 0, ΔR 3, Δv 6.
  F.block<3, 3>(0, 3) = -R_i * skew(d.p);
  F.block<3, 3>(0, 6) = T * Eigen::Matrix3d::Identity();
  F.block<3, 3>(0, 9) = R_i * Jb.block<3, 3>(0, 0);
  F.block<3, 3>(0, 12) = R_i * Jb.block<3, 3>(0, 3);
  F.block<3, 3>(3, 3) = d.R.transpose();
  F.block<3, 3>(3, 12) = Jb.block<3, 3>(3, 3);
  F.block<3, 3>(6, 3) = -R_i * skew(d.v);
  F.block<3, 3>(6, 9) = R_i * Jb.block<3, 3>(6, 0);
  F.block<3, 3>(6, 12) = R_i * Jb.block<3, 3>(6, 3);
  return F;
}

Matrix15d propagate_covariance(const NavState& state_i, const Matrix15d& P_i,
                               const ImuPreintegration& pim) {
  const Matrix15d F = prediction_jacobian(state_i, pim);
  Matrix15d G = Matrix15d::Identity();
  const Eigen::Matrix3d R_i = state_i.R_w_b();
  G.block<3, 3>(0, 0) = R_i;
  G.block<3, 3>(6, 6) = R_i;
  Matrix15d P = F * P_i * F.transpose() + G * pim.covariance() * G.transpose();
  return 0.5 * (P + P.transpose());
}

}  // namespace lpvimo

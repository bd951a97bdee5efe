#include "lpvimo/imu/preintegration.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "config_check.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "midpoint_step.hpp"

namespace lpvimo {

PreintegrationParams PreintegrationParams::load(const ConfigReader& cfg) {
  PreintegrationParams p;
  p.noise = ImuNoiseParams::load(cfg);
  using imu_detail::get_checked;
  get_checked(cfg, "gravity_mps2", p.gravity_mps2);
  get_checked(cfg, "reintegrate_acc_bias_threshold", p.reintegrate_acc_bias_threshold);
  get_checked(cfg, "reintegrate_gyro_bias_threshold", p.reintegrate_gyro_bias_threshold);
  get_checked(cfg, "max_sample_gap_s", p.max_sample_gap_s);
  get_checked(cfg, "max_interval_s", p.max_interval_s);
  get_checked(cfg, "min_variance", p.min_variance);
  return p;
}

ImuSample sample_at(const std::vector<ImuSample>& samples, TimeNs t_ns) {
  if (samples.empty() || t_ns < samples.front().t_ns || t_ns > samples.back().t_ns) {
    throw InputError("IMU stream does not cover stamp " + std::to_string(t_ns) + " ns" +
                     (samples.empty() ? std::string(" (no samples)")
                                      : " (samples span [" + std::to_string(samples.front().t_ns) +
                                            ", " + std::to_string(samples.back().t_ns) + "] ns)"));
  }
  const auto it = std::lower_bound(samples.begin(), samples.end(), t_ns,
                                   [](const ImuSample& s, TimeNs t) { return s.t_ns < t; });
  if (it->t_ns == t_ns) return *it;
  return interpolate(*(it - 1), *it, t_ns);
}

ImuPreintegration::ImuPreintegration(const PreintegrationParams& params,
                                     const Eigen::Vector3d& acc_bias_lin,
                                     const Eigen::Vector3d& gyro_bias_lin)
    : params_(params), acc_bias_lin_(acc_bias_lin), gyro_bias_lin_(gyro_bias_lin) {
  reset_accumulators();
}

void ImuPreintegration::reset_accumulators() {
  delta_q_.setIdentity();
  delta_v_.setZero();
  delta_p_.setZero();
  covariance_.setZero();
  bias_jacobian_.setZero();
}

void ImuPreintegration::add(const ImuSample& s) {
  if (!s.acc_mps2.allFinite() || !s.gyro_radps.allFinite()) {
    throw InputError("IMU sample at " + std::to_string(s.t_ns) + " ns is not finite");
  }
  if (!samples_.empty()) {
    const ImuSample& prev = samples_.back();
    if (s.t_ns <= prev.t_ns) {
      throw InputError("IMU stamps must increase: " + std::to_string(s.t_ns) + " ns after " +
                       std::to_string(prev.t_ns) + " ns");
    }
    if (ns_to_s(s.t_ns - prev.t_ns) > params_.max_sample_gap_s) {
      throw InputError(
          "IMU gap of " + std::to_string(ns_to_s(s.t_ns - prev.t_ns)) + " s between " +
          std::to_string(prev.t_ns) + " and " + std::to_string(s.t_ns) +
          " ns exceeds max_sample_gap_s = " + std::to_string(params_.max_sample_gap_s));
    }
    integrate_step(prev, s);
  }
  samples_.push_back(s);
}

void ImuPreintegration::add_range(const std::vector<ImuSample>& samples, TimeNs t_i_ns,
                                  TimeNs t_j_ns) {
  if (t_j_ns <= t_i_ns) {
    throw InputError("add_range: t_j " + std::to_string(t_j_ns) + " ns must follow t_i " +
                     std::to_string(t_i_ns) + " ns");
  }
  auto it = std::upper_bound(samples.begin(), samples.end(), t_i_ns,
                             [](TimeNs t, const ImuSample& s) { return t < s.t_ns; });
  // add() measures each gap from the previous sample, which may be an interpolated end: a range
  // continuing from one inside an outage split it into pieces that each passed (samples at 0
  // and 0.15 s, limit 0.1 s: ranges [0, 0.075] and [0.075, 0.15] s). Gaps are therefore
  // measured from the last raw sample of `samples` (or a fresh range's start, as before), so
  // consecutive ranges throw exactly when the one range over their union does.
  TimeNs gap_from_ns = t_i_ns;
  const auto add_checked = [&](const ImuSample& s, bool raw) {
    if (ns_to_s(s.t_ns - gap_from_ns) > params_.max_sample_gap_s) {
      throw InputError(
          "add_range: IMU gap of " + std::to_string(ns_to_s(s.t_ns - gap_from_ns)) + " s between " +
          std::to_string(gap_from_ns) + " and " + std::to_string(s.t_ns) +
          " ns exceeds max_sample_gap_s = " + std::to_string(params_.max_sample_gap_s));
    }
    add(s);
    if (raw) gap_from_ns = s.t_ns;
  };
  if (samples_.empty() || samples_.back().t_ns != t_i_ns) {
    add(sample_at(samples, t_i_ns));
  } else if (it != samples.begin()) {
    // Continuing a preintegration that already ends at t_i: its last sample is the start, and
    // the raw sample at or before t_i the origin of the first gap.
    gap_from_ns = (it - 1)->t_ns;
  }
  for (; it != samples.end() && it->t_ns < t_j_ns; ++it) add_checked(*it, true);
  add_checked(sample_at(samples, t_j_ns), false);
}

// One midpoint step: mean (midpoint_step.hpp), then the residual covariance and the bias
// Jacobians, exploiting the block structure of the 15×15 transition. Derivation (docs/imu.md):
// with e = [r_Δp, r_ΔR, r_Δv, r_b_a, r_b_g] (truth minus estimate; rotation on the right),
//   e_k+1 = F·e_k + noise,    F = | I  ½δt·A_vθ  δt·I  ½δt·B_va  ½δt·B_vg |
//                                 | 0  dRᵀ       0     0         B_θg     |
//                                 | 0  A_vθ      I     B_va      B_vg     |
//                                 | 0  0         0     I         0        |
//                                 | 0  0         0     0         I        |
//   A_vθ = −½δt·(R_k·[â]× + R_k+1·[â]×·dRᵀ),  B_va = −½δt·(R_k + R_k+1),
//   B_vg = ½δt²·R_k+1·[â]×·J_r(ω̂δt),  B_θg = −J_r(ω̂δt)·δt.
// The white noise (density σ, discrete variance σ²/δt) enters through the B columns, the bias
// walk adds σ_b²·δt to the bias block. The p row of F is the v row scaled by ½δt plus δt on v,
// so (F·P)_p = P_p + ½δt·(P_v + (F·P)_v) costs no matrix product; with symmetry this leaves
// five 3×3·3×15 and five 9×3·3×3 products per step instead of the 2·15³ of a dense F·P·Fᵀ.
void ImuPreintegration::integrate_step(const ImuSample& s0, const ImuSample& s1) {
  const imu_detail::MidpointStep st = imu_detail::midpoint_step(
      s0, s1, acc_bias_lin_, gyro_bias_lin_, Eigen::Vector3d::Zero(), delta_q_, delta_v_, delta_p_);
  const double dt = st.dt_s;
  const Eigen::Matrix3d Jr = so3_right_jacobian(st.gyro_hat * dt);
  const Eigen::Matrix3d A_hat = skew(st.acc_hat);
  const Eigen::Matrix3d R1_A = st.R1 * A_hat;
  const Eigen::Matrix3d A_vt = -0.5 * dt * (st.R0 * A_hat + R1_A * st.dR.transpose());
  const Eigen::Matrix3d B_va = -0.5 * dt * (st.R0 + st.R1);
  const Eigen::Matrix3d B_vg = 0.5 * dt * dt * R1_A * Jr;
  const Eigen::Matrix3d B_tg = -dt * Jr;
  const Eigen::Matrix3d dRt = st.dR.transpose();

  // X = F·P, row blocks (p 0, θ 3, v 6); its bias rows equal P's and are never needed.
  Matrix15d& P = covariance_;
  Eigen::Matrix<double, 9, 15> X;
  X.middleRows<3>(3) = dRt * P.middleRows<3>(3) + B_tg * P.middleRows<3>(12);
  X.middleRows<3>(6) = A_vt * P.middleRows<3>(3) + P.middleRows<3>(6) + B_va * P.middleRows<3>(9) +
                       B_vg * P.middleRows<3>(12);
  X.middleRows<3>(0) = P.middleRows<3>(0) + 0.5 * dt * (P.middleRows<3>(6) + X.middleRows<3>(6));
  // P = X·Fᵀ, column blocks likewise, for rows 0..8 only: the bias columns of X·Fᵀ are those
  // of X, and the bias rows follow by symmetry.
  P.block<9, 3>(0, 3) = X.block<9, 3>(0, 3) * st.dR + X.block<9, 3>(0, 12) * B_tg.transpose();
  P.block<9, 3>(0, 6) = X.block<9, 3>(0, 3) * A_vt.transpose() + X.block<9, 3>(0, 6) +
                        X.block<9, 3>(0, 9) * B_va.transpose() +
                        X.block<9, 3>(0, 12) * B_vg.transpose();
  P.block<9, 3>(0, 0) =
      X.block<9, 3>(0, 0) + 0.5 * dt * (X.block<9, 3>(0, 6) + P.block<9, 3>(0, 6));
  P.block<9, 6>(0, 9) = X.block<9, 6>(0, 9);
  P.block<6, 9>(9, 0) = X.block<9, 6>(0, 9).transpose();

  // + G·Q·Gᵀ: white noise through the B columns (G_p = ½δt·G_v again), bias walk on the diagonal.
  const double q_a = params_.noise.acc_noise_density * params_.noise.acc_noise_density / dt;
  const double q_g = params_.noise.gyro_noise_density * params_.noise.gyro_noise_density / dt;
  const Eigen::Matrix3d U = q_a * B_va * B_va.transpose() + q_g * B_vg * B_vg.transpose();
  const Eigen::Matrix3d W = q_g * B_tg * B_vg.transpose();  // θ–v block
  const Eigen::Matrix3d T = q_g * B_tg * B_tg.transpose();
  const double h = 0.5 * dt;
  P.block<3, 3>(0, 0) += h * h * U;
  P.block<3, 3>(0, 3) += h * W.transpose();
  P.block<3, 3>(0, 6) += h * U;
  P.block<3, 3>(3, 0) += h * W;
  P.block<3, 3>(3, 3) += T;
  P.block<3, 3>(3, 6) += W;
  P.block<3, 3>(6, 0) += h * U;
  P.block<3, 3>(6, 3) += W.transpose();
  P.block<3, 3>(6, 6) += U;
  const double rw_a = params_.noise.acc_bias_random_walk;
  const double rw_g = params_.noise.gyro_bias_random_walk;
  P.diagonal().segment<3>(9).array() += rw_a * rw_a * dt;
  P.diagonal().segment<3>(12).array() += rw_g * rw_g * dt;

  // Bias Jacobians: the bias columns of the accumulated transition, J ← A·J + B.
  Matrix96d& J = bias_jacobian_;
  const Eigen::Matrix<double, 3, 6> J_v_old = J.middleRows<3>(6);
  J.middleRows<3>(6) = A_vt * J.middleRows<3>(3) + J_v_old;
  J.block<3, 3>(6, 0) += B_va;
  J.block<3, 3>(6, 3) += B_vg;
  J.middleRows<3>(3) = dRt * J.middleRows<3>(3);
  J.block<3, 3>(3, 3) += B_tg;
  J.middleRows<3>(0) += 0.5 * dt * (J_v_old + J.middleRows<3>(6));
}

void ImuPreintegration::reintegrate(const Eigen::Vector3d& acc_bias_lin,
                                    const Eigen::Vector3d& gyro_bias_lin) {
  acc_bias_lin_ = acc_bias_lin;
  gyro_bias_lin_ = gyro_bias_lin;
  reset_accumulators();
  for (size_t k = 1; k < samples_.size(); ++k) integrate_step(samples_[k - 1], samples_[k]);
}

bool ImuPreintegration::reintegrate_if_needed(const Eigen::Vector3d& acc_bias,
                                              const Eigen::Vector3d& gyro_bias) {
  if ((acc_bias - acc_bias_lin_).norm() <= params_.reintegrate_acc_bias_threshold &&
      (gyro_bias - gyro_bias_lin_).norm() <= params_.reintegrate_gyro_bias_threshold) {
    return false;
  }
  reintegrate(acc_bias, gyro_bias);
  return true;
}

ImuDeltas ImuPreintegration::deltas() const {
  ImuDeltas d;
  d.R = delta_q_.toRotationMatrix();
  d.v = delta_v_;
  d.p = delta_p_;
  return d;
}

ImuDeltas ImuPreintegration::corrected_deltas(const Eigen::Vector3d& acc_bias,
                                              const Eigen::Vector3d& gyro_bias) const {
  const Eigen::Vector3d dba = acc_bias - acc_bias_lin_;
  const Eigen::Vector3d dbg = gyro_bias - gyro_bias_lin_;
  const Matrix96d& J = bias_jacobian_;
  ImuDeltas d;
  d.R = delta_q_.toRotationMatrix() * so3_exp(J.block<3, 3>(3, 3) * dbg);
  d.v = delta_v_ + J.block<3, 3>(6, 0) * dba + J.block<3, 3>(6, 3) * dbg;
  d.p = delta_p_ + J.block<3, 3>(0, 0) * dba + J.block<3, 3>(0, 3) * dbg;
  return d;
}

NavState ImuPreintegration::predict(const NavState& i) const {
  const ImuDeltas d = corrected_deltas(i.b_a, i.b_g);
  const double T = dt_s();
  const Eigen::Vector3d g = params_.gravity_w();
  const Eigen::Matrix3d R_i = i.R_w_b();
  NavState j = i;
  j.t_ns = t_j_ns();
  j.q_w_b = Eigen::Quaterniond(orthonormalize(R_i * d.R)).normalized();
  j.v_w = i.v_w + g * T + R_i * d.v;
  j.p_w_b = i.p_w_b + i.v_w * T + 0.5 * g * T * T + R_i * d.p;
  return j;
}

}  // namespace lpvimo

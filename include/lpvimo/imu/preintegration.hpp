// On-manifold IMU preintegration between two keyframes i and j (Forster et al., T-RO 2017),
// integrated with the midpoint rule. Full derivation: docs/imu.md.
//
// Deltas in frame b_i, gravity-free, for a bias linearisation point (b̄_a, b̄_g):
//   ΔR_ij = Π Exp(ω̂_k·δt),  Δv_ij = Σ ā_k·δt,  Δp_ij = Σ (Δv_k·δt + ½·ā_k·δt²),
//   ω̂_k = ½(ω_k + ω_k+1) − b̄_g,  â_k = ½(a_k + a_k+1) − b̄_a,  ā_k = ½(ΔR_k + ΔR_k+1)·â_k.
// The 15×15 covariance is that of the IMU residual [r_Δp, r_ΔR, r_Δv, r_b_a, r_b_g] at the
// true states (imu_factor.hpp), including the bias random walk over the interval and its
// correlation with the deltas; the 9×6 bias Jacobians give the first-order correction
//   ΔR(b) = ΔR·Exp(J_R,g·δb_g),  Δv(b) = Δv + J_v,a·δb_a + J_v,g·δb_g,  Δp likewise,
// with δb = b − b̄. When δb exceeds a threshold the stored samples are re-integrated at the new
// bias (reintegrate_if_needed).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/imu/imu_noise.hpp"
#include "lpvimo/imu/imu_sample.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {

using Matrix15d = Eigen::Matrix<double, 15, 15>;
/// Bias Jacobian: rows [Δp, ΔR, Δv] (9), columns [b_a, b_g] (6).
using Matrix96d = Eigen::Matrix<double, 9, 6>;

/// Settings of the preintegration and the IMU factor.
struct PreintegrationParams {
  ImuNoiseParams noise;                           ///< error model (docs/imu.md)
  double gravity_mps2 = 9.81;                     ///< g_w = (0, 0, −gravity_mps2)
  double reintegrate_acc_bias_threshold = 0.1;    ///< |δb_a| [m/s²] that triggers re-integration
  double reintegrate_gyro_bias_threshold = 0.01;  ///< |δb_g| [rad/s] that triggers it
  double max_sample_gap_s = 0.1;  ///< larger gaps between consecutive samples are an InputError
  double max_interval_s = 30.0;   ///< longer i→j intervals are refused by the factor
  double min_variance = 1e-12;    ///< eigenvalue floor of the covariance before whitening

  /// Keys: the ImuNoiseParams keys, gravity_mps2, reintegrate_acc_bias_threshold,
  /// reintegrate_gyro_bias_threshold, max_sample_gap_s, max_interval_s, min_variance.
  static PreintegrationParams load(const ConfigReader& cfg);
  Eigen::Vector3d gravity_w() const { return Eigen::Vector3d(0.0, 0.0, -gravity_mps2); }
};

/// The preintegrated deltas with their first-order bias correction applied.
struct ImuDeltas {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< ΔR_ij = R_w_biᵀ·R_w_bj
  Eigen::Vector3d v = Eigen::Vector3d::Zero();      ///< Δv_ij [m/s], in b_i, gravity-free
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< Δp_ij [m], in b_i, gravity-free
};

class ImuPreintegration {
 public:
  /// Starts empty at the bias linearisation point (b̄_a [m/s²], b̄_g [rad/s]).
  ImuPreintegration(const PreintegrationParams& params, const Eigen::Vector3d& acc_bias_lin,
                    const Eigen::Vector3d& gyro_bias_lin);

  /// Appends a sample. The first sample sets t_i; each later one integrates the step from the
  /// previous one. Non-finite values, stamps not increasing, or a gap above max_sample_gap_s
  /// throw InputError naming the stamps.
  void add(const ImuSample& sample);

  /// Appends the stream restricted to [t_i_ns, t_j_ns], interpolated linearly at both ends.
  /// `samples` must be sorted and cover [t_i, t_j] (InputError otherwise). May continue a
  /// preintegration that ends at t_i.
  void add_range(const std::vector<ImuSample>& samples, TimeNs t_i_ns, TimeNs t_j_ns);

  /// Re-integrates all stored samples at a new linearisation point.
  void reintegrate(const Eigen::Vector3d& acc_bias_lin, const Eigen::Vector3d& gyro_bias_lin);
  /// Re-integrates when |b_a − b̄_a| or |b_g − b̄_g| exceeds its threshold; true if it did.
  bool reintegrate_if_needed(const Eigen::Vector3d& acc_bias, const Eigen::Vector3d& gyro_bias);

  /// Deltas at the linearisation point.
  ImuDeltas deltas() const;
  /// Deltas corrected to first order for biases (b_a, b_g).
  ImuDeltas corrected_deltas(const Eigen::Vector3d& acc_bias,
                             const Eigen::Vector3d& gyro_bias) const;
  /// State at t_j from the state at t_i (its biases are used for the correction and kept).
  NavState predict(const NavState& state_i) const;

  /// Covariance of [r_Δp, r_ΔR, r_Δv, r_b_a, r_b_g] (units m, rad, m/s, m/s², rad/s).
  const Matrix15d& covariance() const { return covariance_; }
  /// d(Δp, ΔR, Δv)/d(b_a, b_g) at the linearisation point (ΔR on the right tangent).
  const Matrix96d& bias_jacobian() const { return bias_jacobian_; }

  TimeNs t_i_ns() const { return samples_.empty() ? 0 : samples_.front().t_ns; }
  TimeNs t_j_ns() const { return samples_.empty() ? 0 : samples_.back().t_ns; }
  /// t_j − t_i [s].
  double dt_s() const { return ns_to_s(t_j_ns() - t_i_ns()); }
  const Eigen::Vector3d& acc_bias_lin() const { return acc_bias_lin_; }
  const Eigen::Vector3d& gyro_bias_lin() const { return gyro_bias_lin_; }
  const PreintegrationParams& params() const { return params_; }
  /// The samples integrated so far (including interpolated end samples).
  const std::vector<ImuSample>& samples() const { return samples_; }

 private:
  void reset_accumulators();
  void integrate_step(const ImuSample& s0, const ImuSample& s1);

  PreintegrationParams params_;
  Eigen::Vector3d acc_bias_lin_;
  Eigen::Vector3d gyro_bias_lin_;
  std::vector<ImuSample> samples_;
  Eigen::Quaterniond delta_q_;
  Eigen::Vector3d delta_v_;
  Eigen::Vector3d delta_p_;
  Matrix15d covariance_;
  Matrix96d bias_jacobian_;
};

/// The sample stream resampled at t_ns: linear interpolation between its neighbours
/// (InputError if t_ns is outside the stream).
ImuSample sample_at(const std::vector<ImuSample>& samples, TimeNs t_ns);

}  // namespace lpvimo

// A dense reference for ImuPreintegration: the same midpoint model with the full 15×15
// transition F and 15×12 noise matrix G built explicitly, P ← F·P·Fᵀ + G·Q·Gᵀ and Φ ← F·Φ.
// Slow by design; used by tests (the block-structured propagation must match it) and by the
// benchmark (its cost is the yardstick).
#pragma once

#include "lpvimo/imu/preintegration.hpp"

namespace lpvimo {

class DensePreintegrationReference {
 public:
  DensePreintegrationReference(const PreintegrationParams& params,
                               const Eigen::Vector3d& acc_bias_lin,
                               const Eigen::Vector3d& gyro_bias_lin);
  /// Appends a sample (stamps must increase; no other checks: this is a reference).
  void add(const ImuSample& sample);

  ImuDeltas deltas() const;
  const Matrix15d& covariance() const { return covariance_; }
  /// Rows [Δp, ΔR, Δv], columns [b_a, b_g] of the accumulated transition Φ.
  Matrix96d bias_jacobian() const { return transition_.block<9, 6>(0, 9); }

 private:
  PreintegrationParams params_;
  Eigen::Vector3d acc_bias_lin_, gyro_bias_lin_;
  bool has_previous_ = false;
  ImuSample previous_;
  Eigen::Quaterniond delta_q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d delta_v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_p_ = Eigen::Vector3d::Zero();
  Matrix15d covariance_ = Matrix15d::Zero();
  Matrix15d transition_ = Matrix15d::Identity();
};

}  // namespace lpvimo

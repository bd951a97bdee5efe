// The Estimator's LiDAR stage for one scan: preprocessing, IMU-driven deskew, features and
// scan-to-map registration from the IMU prediction; and the local map the registrations use.
#pragma once

#include <optional>
#include <vector>

#include "lpvimo/backend/estimator_config.hpp"
#include "lpvimo/backend/health.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/imu/imu_propagation.hpp"
#include "lpvimo/lidar/feature_extractor.hpp"
#include "lpvimo/lidar/local_map.hpp"
#include "lpvimo/lidar/scan_registration.hpp"

namespace lpvimo {

/// What one scan produced.
struct LidarStep {
  ScanFeatures features;                  ///< in the LiDAR frame at the scan stamp
  std::optional<RegistrationResult> reg;  ///< absent when the map was still empty
};

class LidarFrontend {
 public:
  LidarFrontend(const LidarFrontendConfig& config, const SE3& T_b_l,
                const PropagationParams& propagation);

  /// Preprocesses `scan`, deskews it with the IMU from the predicted state at its stamp and
  /// extracts its features (frame l at the scan stamp). Counts into `health`. Without samples
  /// (a sweep inside an IMU outage) the deskew holds the predicted velocity and the body rate
  /// `omega_b_without_imu` [rad/s] constant.
  ScanFeatures features(const LidarScan& scan, double sweep_s, const NavState& predicted,
                        const std::vector<ImuSample>& sweep_imu, LidarHealth& health,
                        ScanTiming& timing,
                        const Eigen::Vector3d& omega_b_without_imu = Eigen::Vector3d::Zero()) const;

  /// features(), then registration against the local map (none while the map is empty), with
  /// the prediction and its body pose covariance `P_pose_b` ([δp, δθ], docs/conventions.md) as
  /// the registration prior when `use_prediction_prior` is set.
  LidarStep process(const LidarScan& scan, double sweep_s, const NavState& predicted,
                    const Matrix6d& P_pose_b, const std::vector<ImuSample>& sweep_imu,
                    LidarHealth& health, ScanTiming& timing) const;

  /// Registers features against the map alone (no prior), from the body pose `T_w_b` (the
  /// LiDAR pose T_w_b·T_b_l); with `config` instead of the frontend's own registration settings
  /// when given.
  RegistrationResult register_from(const ScanFeatures& features, const SE3& T_w_b,
                                   const RegistrationConfig* config = nullptr) const;
  const LidarFrontendConfig& config() const { return config_; }

  /// Whether the optimized pose calls for a keyframe (distance / angle since the last one).
  bool wants_keyframe(const SE3& T_w_b) const;
  /// Inserts the scan's features into the local map at the optimized body pose.
  void add_keyframe(const SE3& T_w_b, const ScanFeatures& features);
  bool map_empty() const { return map_.num_keyframes() == 0; }
  const SE3& T_b_l() const { return T_b_l_; }

 private:
  LidarFrontendConfig config_;
  SE3 T_b_l_;
  PropagationParams propagation_;
  LocalMap map_;
};

}  // namespace lpvimo

#include "lidar_frontend.hpp"

#include "imu_scan_motion.hpp"
#include "lpvimo/backend/lidar_measurement.hpp"
#include "lpvimo/lidar/deskew.hpp"
#include "lpvimo/lidar/scan_preprocess.hpp"
#include "stage_clock.hpp"

namespace lpvimo {

LidarFrontend::LidarFrontend(const LidarFrontendConfig& config, const SE3& T_b_l,
                             const PropagationParams& propagation)
    : config_(config), T_b_l_(T_b_l), propagation_(propagation), map_(config.map) {}

ScanFeatures LidarFrontend::features(const LidarScan& scan, double sweep_s,
                                     const NavState& predicted,
                                     const std::vector<ImuSample>& sweep_imu, LidarHealth& health,
                                     ScanTiming& timing,
                                     const Eigen::Vector3d& omega_b_without_imu) const {
  auto t = StageClock::now();
  ScanHealth scan_health;
  LidarScan clean = preprocess_scan(scan, config_.preprocess, &scan_health);
  health.points_dropped += scan_health.input_points - scan_health.kept_points;
  timing.preprocess_ms = ms_since(t);

  t = StageClock::now();
  if (clean.has_time && sweep_imu.empty()) {
    // Inside an IMU outage: the predicted velocity and the given rate, held constant.
    deskew_scan(
        clean,
        ConstantTwistMotion(omega_b_without_imu, predicted.R_w_b().transpose() * predicted.v_w),
        T_b_l_);
  } else if (clean.has_time) {
    const ImuScanMotion motion(predicted, sweep_imu, sweep_s, config_.deskew_knots, propagation_);
    deskew_scan(clean, motion, T_b_l_);
  } else {
    ++health.scans_without_time;
  }
  timing.deskew_ms = ms_since(t);

  t = StageClock::now();
  ScanFeatures f = extract_features(clean, config_.preprocess.num_rings, config_.features);
  timing.features_ms = ms_since(t);
  return f;
}

LidarStep LidarFrontend::process(const LidarScan& scan, double sweep_s, const NavState& predicted,
                                 const Matrix6d& P_pose_b, const std::vector<ImuSample>& sweep_imu,
                                 LidarHealth& health, ScanTiming& timing) const {
  LidarStep step;
  step.features = features(scan, sweep_s, predicted, sweep_imu, health, timing);

  // The map frame is the world frame: register from the IMU-predicted LiDAR pose. Its covariance
  // in the LiDAR tangent is A·P_b·Aᵀ with A = ∂δ_l/∂δ_b (lidar_measurement.hpp).
  const auto t = StageClock::now();
  if (!map_empty()) {
    const SE3 T_w_l = predicted.T_w_b() * T_b_l_;
    std::optional<RegistrationPrior> prior;
    if (config_.use_prediction_prior) {
      const Matrix6d A = lidar_from_body_tangent(T_w_l, T_b_l_);
      Matrix6d P_l = A * P_pose_b * A.transpose();
      P_l = 0.5 * (P_l + P_l.transpose());
      prior = RegistrationPrior{T_w_l, P_l.ldlt().solve(Matrix6d::Identity())};
    }
    step.reg =
        register_scan(step.features, map_, T_w_l, config_.registration, prior ? &*prior : nullptr);
  }
  timing.registration_ms = ms_since(t);
  return step;
}

RegistrationResult LidarFrontend::register_from(const ScanFeatures& features, const SE3& T_w_b,
                                                const RegistrationConfig* config) const {
  return register_scan(features, map_, T_w_b * T_b_l_, config ? *config : config_.registration);
}

bool LidarFrontend::wants_keyframe(const SE3& T_w_b) const {
  return map_.is_new_keyframe(T_w_b * T_b_l_);
}

void LidarFrontend::add_keyframe(const SE3& T_w_b, const ScanFeatures& features) {
  map_.add_keyframe(T_w_b * T_b_l_, features);
}

}  // namespace lpvimo

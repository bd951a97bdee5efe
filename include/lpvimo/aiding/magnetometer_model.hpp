// Magnetometer measurement model (derivation in docs/factors.md §1):
//   m = S·B_m + h            raw reading m [µT], soft iron S, hard iron h, B_m the true field in
//                            the magnetometer frame;  B_m = R_b_mᵀ·R_w_bᵀ·B_w
//   B_w = F·(cos I·sin D, cos I·cos D, −sin I)   the Earth field in ENU (D declination east of
//                            north, I dip below the horizon).
// The heading is "tilt compensated" by using the full attitude: the measured field rotated into
// the world, B̂_w = R_w_b·R_b_m·B_m, must have the azimuth of the reference field; the yaw error
//   ψ_err = wrap(α_ref − α(B̂_w)),  α(v) = atan2(v_y, v_x),
// is the rotation about world z that aligns the two. It does not depend on the body axes (EuRoC's
// body x points up) and is singular only for a vertical field.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "lpvimo/io/dataset.hpp"
#include "lpvimo/io/dataset_calib.hpp"

namespace lpvimo {

class MagnetometerModel {
 public:
  /// Throws ConfigError when field_uT ≤ 0 or the soft-iron matrix is singular.
  explicit MagnetometerModel(const MagCalib& calib);

  /// Hard/soft-iron corrected field in the magnetometer frame: B_m = S⁻¹(m − h) [µT].
  Eigen::Vector3d calibrated_m(const Eigen::Vector3d& raw_uT) const;
  /// Calibrated field in the body frame: B_b = R_b_m·B_m [µT].
  Eigen::Vector3d calibrated_b(const Eigen::Vector3d& raw_uT) const;

  /// The reference (Earth) field in the ENU world frame [µT].
  const Eigen::Vector3d& field_w() const { return field_w_; }
  /// Its azimuth α_ref = atan2(B_w,y, B_w,x) in the world xy plane [rad].
  double reference_azimuth() const { return azimuth_ref_; }
  /// Reference magnitude F [µT] and dip I [rad].
  double field_norm_uT() const { return field_norm_uT_; }
  double inclination_rad() const { return inclination_rad_; }

  /// ψ_err = wrap(α_ref − α(R_w_b·B_b)) [rad]: the world-z rotation that makes R_w_b agree with
  /// the field. Only R_w_b's tilt matters for the result's use as a yaw correction.
  double yaw_error(const Eigen::Vector3d& B_b_uT, const Eigen::Matrix3d& R_w_b) const;
  /// The measured ENU yaw: yaw_of(Rz(ψ_err)·R_w_b) [rad] (yaw 0 = body x east).
  double measured_yaw(const Eigen::Vector3d& B_b_uT, const Eigen::Matrix3d& R_w_b) const;
  /// Dip of a calibrated body field seen with attitude R_w_b: asin(−ẑᵀ·R_w_b·B_b/|B_b|) [rad].
  double measured_inclination(const Eigen::Vector3d& B_b_uT, const Eigen::Matrix3d& R_w_b) const;

  /// Initial attitude from a static window: Rz(ψ_err)·R_tilt with B_b the mean calibrated field
  /// over the window and R_tilt any attitude with the right gravity direction (yaw free).
  Eigen::Matrix3d initial_attitude(const Eigen::Vector3d& mean_B_b_uT,
                                   const Eigen::Matrix3d& R_tilt) const;

  /// The same from the raw readings of a static window (calibrated, then averaged). Throws
  /// InputError for an empty window or a non-finite reading (naming its stamp).
  Eigen::Matrix3d initial_attitude(const std::vector<MagSample>& static_window,
                                   const Eigen::Matrix3d& R_tilt) const;

  const MagCalib& calib() const { return calib_; }

 private:
  MagCalib calib_;
  Eigen::Matrix3d S_inv_;
  Eigen::Matrix3d R_b_m_;
  Eigen::Vector3d field_w_;
  double field_norm_uT_ = 0.0, inclination_rad_ = 0.0, azimuth_ref_ = 0.0;
};

/// Azimuth atan2(v_y, v_x) of a world vector's horizontal part [rad].
double horizontal_azimuth(const Eigen::Vector3d& v_w);

}  // namespace lpvimo

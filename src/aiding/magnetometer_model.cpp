#include "lpvimo/aiding/magnetometer_model.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {

double horizontal_azimuth(const Eigen::Vector3d& v_w) { return std::atan2(v_w.y(), v_w.x()); }

MagnetometerModel::MagnetometerModel(const MagCalib& calib) : calib_(calib) {
  if (!(calib.field_uT > 0.0)) {
    throw ConfigError("magnetometer calibration: field_uT must be > 0 (got " +
                      std::to_string(calib.field_uT) + ")");
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(calib.soft_iron);
  if (!lu.isInvertible() || std::abs(calib.soft_iron.determinant()) < 1e-9) {
    throw ConfigError("magnetometer calibration: soft_iron is singular");
  }
  S_inv_ = lu.inverse();
  R_b_m_ = calib.base.T_b_s.rotation();
  const double D = calib.declination_deg * M_PI / 180.0;
  inclination_rad_ = calib.inclination_deg * M_PI / 180.0;
  field_norm_uT_ = calib.field_uT;
  field_w_ = field_norm_uT_ * Eigen::Vector3d(std::cos(inclination_rad_) * std::sin(D),
                                              std::cos(inclination_rad_) * std::cos(D),
                                              -std::sin(inclination_rad_));
  azimuth_ref_ = horizontal_azimuth(field_w_);
}

Eigen::Vector3d MagnetometerModel::calibrated_m(const Eigen::Vector3d& raw_uT) const {
  return S_inv_ * (raw_uT - calib_.hard_iron_uT);
}

Eigen::Vector3d MagnetometerModel::calibrated_b(const Eigen::Vector3d& raw_uT) const {
  return R_b_m_ * calibrated_m(raw_uT);
}

double MagnetometerModel::yaw_error(const Eigen::Vector3d& B_b_uT,
                                    const Eigen::Matrix3d& R_w_b) const {
  return wrap_angle(azimuth_ref_ - horizontal_azimuth(R_w_b * B_b_uT));
}

double MagnetometerModel::measured_yaw(const Eigen::Vector3d& B_b_uT,
                                       const Eigen::Matrix3d& R_w_b) const {
  return yaw_of(initial_attitude(B_b_uT, R_w_b));
}

double MagnetometerModel::measured_inclination(const Eigen::Vector3d& B_b_uT,
                                               const Eigen::Matrix3d& R_w_b) const {
  const double n = B_b_uT.norm();
  if (!(n > 0.0)) return 0.0;
  return std::asin(std::clamp(-(R_w_b * B_b_uT).z() / n, -1.0, 1.0));
}

Eigen::Matrix3d MagnetometerModel::initial_attitude(const Eigen::Vector3d& mean_B_b_uT,
                                                    const Eigen::Matrix3d& R_tilt) const {
  const double psi = yaw_error(mean_B_b_uT, R_tilt);
  return so3_exp(Eigen::Vector3d(0, 0, psi)) * R_tilt;
}

Eigen::Matrix3d MagnetometerModel::initial_attitude(const std::vector<MagSample>& window,
                                                    const Eigen::Matrix3d& R_tilt) const {
  if (window.empty()) throw InputError("magnetometer initial heading: empty static window");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const MagSample& s : window) {
    if (!s.field_uT.allFinite()) {
      throw InputError("magnetometer initial heading: non-finite reading at t_ns " +
                       std::to_string(s.t_ns));
    }
    sum += calibrated_b(s.field_uT);
  }
  return initial_attitude(Eigen::Vector3d(sum / static_cast<double>(window.size())), R_tilt);
}

}  // namespace lpvimo

#include "lpvimo/aiding/magnetometer_gate.hpp"

#include <cmath>

#include "lpvimo/io/config_reader.hpp"
#include "positive_key.hpp"

namespace lpvimo {

MagnetometerGateConfig MagnetometerGateConfig::load(const ConfigReader& s) {
  MagnetometerGateConfig c;
  read_positive(s, "max_norm_deviation_uT", c.max_norm_deviation_uT);
  read_positive(s, "max_dip_deviation_deg", c.max_dip_deviation_deg);
  read_positive(s, "max_heading_deviation_deg", c.max_heading_deviation_deg);
  return c;
}

MagnetometerGate::MagnetometerGate(const MagnetometerModel& model,
                                   const MagnetometerGateConfig& config)
    : model_(model), config_(config) {}

MagnetometerGateResult MagnetometerGate::evaluate(const Eigen::Vector3d& B_b_uT,
                                                  const Eigen::Matrix3d& R_w_b,
                                                  bool check_heading) {
  constexpr double kDeg = M_PI / 180.0;
  MagnetometerGateResult r;
  r.norm_deviation_uT = B_b_uT.norm() - model_.field_norm_uT();
  r.dip_deviation_rad = model_.measured_inclination(B_b_uT, R_w_b) - model_.inclination_rad();
  r.yaw_error_rad = model_.yaw_error(B_b_uT, R_w_b);
  r.norm_ok = std::abs(r.norm_deviation_uT) <= config_.max_norm_deviation_uT;
  r.dip_ok = std::abs(r.dip_deviation_rad) <= config_.max_dip_deviation_deg * kDeg;
  r.heading_ok =
      !check_heading || std::abs(r.yaw_error_rad) <= config_.max_heading_deviation_deg * kDeg;
  ++counts_.evaluated;
  if (!r.norm_ok) ++counts_.rejected_norm;
  if (!r.dip_ok) ++counts_.rejected_dip;
  if (!r.heading_ok) ++counts_.rejected_heading;
  if (r.accepted()) ++counts_.accepted;
  return r;
}

}  // namespace lpvimo

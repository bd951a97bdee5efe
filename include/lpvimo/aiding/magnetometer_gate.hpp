// Validity gates for one calibrated magnetometer reading (docs/factors.md §3). A local
// disturbance (steel, motors, cables) changes the field's magnitude and direction; the Earth
// field's magnitude F and dip I are known, so
//   norm gate:     | |B_b| − F |            ≤ max_norm_deviation_uT
//   dip gate:      | I(B_b, R_w_b) − I |    ≤ max_dip_deviation_deg   (needs the tilt)
//   heading gate:  | ψ_err(B_b, R_w_b) |    ≤ max_heading_deviation_deg
// The last is the paper's threshold on |measured − estimated heading| (§III-D-2). Each gate
// counts its own rejections; a reading is fused only when all three pass.
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include "lpvimo/aiding/magnetometer_model.hpp"

namespace lpvimo {

class ConfigReader;

struct MagnetometerGateConfig {
  double max_norm_deviation_uT = 2.0;       ///< field-norm gate [µT]
  double max_dip_deviation_deg = 4.0;       ///< inclination gate [deg]
  double max_heading_deviation_deg = 10.0;  ///< |measured − estimated heading| gate [deg]
  /// Reads the keys above (all optional); throws ConfigError for values ≤ 0.
  static MagnetometerGateConfig load(const ConfigReader& section);
};

/// What the three gates said about one reading.
struct MagnetometerGateResult {
  double norm_deviation_uT = 0.0;  ///< |B_b| − F [µT]
  double dip_deviation_rad = 0.0;  ///< I_meas − I [rad]
  double yaw_error_rad = 0.0;      ///< ψ_err [rad]
  bool norm_ok = false, dip_ok = false, heading_ok = false;
  bool accepted() const { return norm_ok && dip_ok && heading_ok; }
};

/// Per-gate counts (a reading failing two gates counts in both).
struct MagnetometerGateCounts {
  std::size_t evaluated = 0, accepted = 0;
  std::size_t rejected_norm = 0, rejected_dip = 0, rejected_heading = 0;
};

class MagnetometerGate {
 public:
  /// `model` is referenced, not copied: it must outlive the gate.
  MagnetometerGate(const MagnetometerModel& model, const MagnetometerGateConfig& config);

  /// Evaluates the gates for a calibrated body field B_b [µT] at the estimated attitude R_w_b
  /// and updates the counts. `check_heading` = false skips the heading gate (before the heading
  /// is initialised); it then passes.
  MagnetometerGateResult evaluate(const Eigen::Vector3d& B_b_uT, const Eigen::Matrix3d& R_w_b,
                                  bool check_heading = true);

  const MagnetometerGateCounts& counts() const { return counts_; }
  const MagnetometerGateConfig& config() const { return config_; }

 private:
  const MagnetometerModel& model_;
  MagnetometerGateConfig config_;
  MagnetometerGateCounts counts_;
};

}  // namespace lpvimo

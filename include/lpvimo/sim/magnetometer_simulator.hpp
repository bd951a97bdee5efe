// Simulated 3-axis magnetometer (PNI RM3100 class): the Earth field from declination and
// inclination, plus the world's local disturbance zones, seen in the sensor frame and distorted
// by soft iron S and hard iron h:  m = S·R_w_mᵀ·(B_earth_w + B_dist_w(p_m)) + h + n,  n ~ N(0, σ²).
#pragma once

#include <Eigen/Core>
#include <random>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/io/dataset.hpp"
#include "lpvimo/sim/world.hpp"

namespace lpvimo {

struct MagnetometerSimConfig {
  double rate_hz = 50.0;                         ///< [Hz]
  double field_uT = 53.0;                        ///< Earth field magnitude [µT]
  double declination_deg = -8.0;                 ///< east of true north [deg]
  double inclination_deg = 60.0;                 ///< dip below the horizon [deg]
  Eigen::Vector3d hard_iron_uT{3.5, -2.0, 5.0};  ///< [µT]
  Eigen::Matrix3d soft_iron =
      (Eigen::Matrix3d() << 1.04, 0.02, -0.01, 0.02, 0.97, 0.015, -0.01, 0.015, 1.01).finished();
  double noise_uT = 0.1;  ///< white noise std per axis [µT]

  /// The Earth field in the ENU world frame [µT].
  Eigen::Vector3d earth_field_w() const;
};

/// One reading with the magnetometer at pose T_w_m; stamped t_ns.
MagSample simulate_magnetometer(const MagnetometerSimConfig& config, const World& world,
                                const SE3& T_w_m, TimeNs t_ns, std::mt19937_64& rng);

}  // namespace lpvimo

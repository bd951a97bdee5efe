#include "lpvimo/sim/magnetometer_simulator.hpp"

#include <cmath>

namespace lpvimo {

Eigen::Vector3d MagnetometerSimConfig::earth_field_w() const {
  const double D = declination_deg * M_PI / 180.0, I = inclination_deg * M_PI / 180.0;
  // ENU: horizontal part points to magnetic north (north turned east by D), vertical part down.
  return field_uT *
         Eigen::Vector3d(std::cos(I) * std::sin(D), std::cos(I) * std::cos(D), -std::sin(I));
}

MagSample simulate_magnetometer(const MagnetometerSimConfig& c, const World& world,
                                const SE3& T_w_m, TimeNs t_ns, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, c.noise_uT);
  const Eigen::Vector3d B_w = c.earth_field_w() + world.disturbance_uT(T_w_m.translation());
  MagSample s;
  s.t_ns = t_ns;
  s.field_uT = c.soft_iron * (T_w_m.rotation().transpose() * B_w) + c.hard_iron_uT;
  for (int i = 0; i < 3; ++i) s.field_uT[i] += n(rng);
  return s;
}

}  // namespace lpvimo

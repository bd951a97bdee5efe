// Shared set-up of the magnetometer tests: a calibration matching the simulator's sensor.
#pragma once

#include "lpvimo/io/dataset_calib.hpp"
#include "lpvimo/sim/magnetometer_simulator.hpp"

namespace lpvimo::test {

/// The MagCalib that describes `sim` exactly, mounted with T_b_m.
inline MagCalib calib_of(const MagnetometerSimConfig& sim, const SE3& T_b_m) {
  MagCalib c;
  c.base.T_b_s = T_b_m;
  c.hard_iron_uT = sim.hard_iron_uT;
  c.soft_iron = sim.soft_iron;
  c.noise_uT = sim.noise_uT;
  c.field_uT = sim.field_uT;
  c.declination_deg = sim.declination_deg;
  c.inclination_deg = sim.inclination_deg;
  return c;
}

}  // namespace lpvimo::test

// Output files of lpvimo_run: timing.csv, health.csv, states.csv, magnetometer.csv and the
// summary.
#pragma once

#include <fstream>
#include <string>

#include "lpvimo/estimator.hpp"

namespace lpvimo::run {

/// One row per processed scan: stage times [ms].
class TimingCsv {
 public:
  explicit TimingCsv(const std::string& path);
  void write(const StateUpdate& r);

 private:
  std::ofstream out_;
};

/// One row per processed scan: estimator and sensor status with the counters.
class HealthCsv {
 public:
  explicit HealthCsv(const std::string& path);
  void write(const StateUpdate& r, const Health& h);

 private:
  std::ofstream out_;
};

/// One row per state as optimized when it was added (states.csv): the velocity and the biases
/// next to trajectory.tum's pose, so that bias excursions can be seen.
class StatesCsv {
 public:
  explicit StatesCsv(const std::string& path);
  void write(const StateUpdate& r);

 private:
  std::ofstream out_;
};

/// One row per magnetometer reading the estimator's gates evaluated (magnetometer.csv), so the
/// verdicts can be compared with where the disturbances are (lpvimo_magzones).
class MagnetometerCsv {
 public:
  explicit MagnetometerCsv(const std::string& path);
  void write(const MagnetometerDecision& d);

 private:
  std::ofstream out_;
};

/// The final counters of every subsystem, as text (printed and written to summary.txt).
std::string health_summary(const Health& h);

}  // namespace lpvimo::run

// Output files of lpvimo_run: timing.csv, health.csv and the summary.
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

/// The final counters of every subsystem, as text (printed and written to summary.txt).
std::string health_summary(const Health& h);

}  // namespace lpvimo::run

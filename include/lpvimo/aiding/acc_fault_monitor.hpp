// Accelerometer fault detection from the IMU-vs-flow velocity consistency (docs/factors.md §6.4).
//
// An accelerometer offset that appears in flight (the Crazyflie's vibration artefact: 1–3 m/s²
// within a second of take-off, traj1/traj13) is far outside the bias random walk, so the IMU
// prediction keeps running away from the flow. At every new window state the estimator gives
// the monitor the flow's horizontal body-velocity innovation ν_k [m/s] at the IMU-predicted
// state (mean over the readings attached to the state) and its variance under H0 (a
// consistent IMU): s²_k = σ_flow²·d̄²/n_k + σ²_v,pred (reading noise plus the predicted
// velocity's variance, per axis). Over the last `window_s` the generalised likelihood ratio
// for a constant shift μ of the innovation mean is
//     μ̂ = Σ ν_k/s²_k / Σ 1/s²_k,     T = μ̂ᵀμ̂ · Σ 1/s²_k   ~ χ²(2) under H0,
// whose 2-dof tail is exactly P(T > t) = exp(−t/2): the fault is declared when
// T > −2·ln(false_alarm_probability) and cleared when T < −2·ln(clear_probability).
// While it is declared, the IMU factors use `fault_acc_bias_random_walk` so that the bias
// state can follow the offset, and `fault_acc_noise_density` for the broadband part of the
// faulty readings (when larger than the nominal noise); the height tracker does not re-anchor (a
// height innovation is then explained by the IMU, not by the ground).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <deque>

#include "lpvimo/core/time.hpp"

namespace lpvimo {

class ConfigReader;

struct AccFaultConfig {
  bool enabled = false;
  double window_s = 1.0;                    ///< sliding window of the mean-shift test [s]
  double false_alarm_probability = 1e-3;    ///< per test under H0; threshold −2·ln(p)
  double clear_probability = 0.1;           ///< the fault clears below −2·ln(p) (hysteresis)
  double fault_acc_bias_random_walk = 1.0;  ///< acc-bias random walk while faulty [m/s³/√Hz]
  double fault_acc_noise_density = 0.0;  ///< acc white noise while faulty [m/s²/√Hz]; 0: nominal
  /// Hold the flow scale for the rest of the run once a fault has been declared (an
  /// accelerometer that vibrates once is not trusted to calibrate the flow again).
  bool hold_scale_after_fault = false;
  /// Keys as the members; probabilities in (0, 1) with clear > false alarm; ConfigError else.
  static AccFaultConfig load(const ConfigReader& section);
};

struct AccFaultCounts {
  std::size_t tested = 0;      ///< states with a flow innovation
  std::size_t in_fault = 0;    ///< states spent with the fault declared
  std::size_t onsets = 0;      ///< times the fault was declared
  double max_statistic = 0.0;  ///< largest T seen
  TimeNs first_onset_ns = 0;   ///< stamp of the first declaration (0: never)
};

class AccelerometerFaultMonitor {
 public:
  explicit AccelerometerFaultMonitor(const AccFaultConfig& config);

  /// One state's innovation ν [m/s] with its per-axis H0 variance [m²/s²] (> 0, finite;
  /// InputError otherwise). Returns whether the fault is declared after this state.
  bool add(TimeNs t_ns, const Eigen::Vector2d& innovation_mps, double variance_m2ps2);
  bool fault() const { return fault_; }
  /// The IMU is verified consistent: a full window has been tested and T is below the clear
  /// threshold (stricter than "no fault": the band between the thresholds is not verified).
  bool verified() const { return !fault_ && full_window_ && statistic_ < clear_threshold(); }
  double statistic() const { return statistic_; }
  const AccFaultCounts& counts() const { return counts_; }
  /// Thresholds on T for declaring and clearing.
  double declare_threshold() const;
  double clear_threshold() const;

 private:
  struct Entry {
    TimeNs t_ns;
    Eigen::Vector2d weighted;  // ν/s²
    double weight;             // 1/s²
  };
  AccFaultConfig config_;
  std::deque<Entry> window_;
  bool fault_ = false;
  bool full_window_ = false;
  TimeNs first_t_ns_ = 0;
  double statistic_ = 0.0;
  AccFaultCounts counts_;
};

}  // namespace lpvimo

#include "lpvimo/aiding/acc_fault_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "positive_key.hpp"

namespace lpvimo {

AccFaultConfig AccFaultConfig::load(const ConfigReader& s) {
  AccFaultConfig c;
  s.get("enabled", c.enabled);
  read_positive(s, "window_s", c.window_s);
  read_positive(s, "false_alarm_probability", c.false_alarm_probability);
  read_positive(s, "clear_probability", c.clear_probability);
  read_positive(s, "fault_acc_bias_random_walk", c.fault_acc_bias_random_walk);
  read_non_negative(s, "fault_acc_noise_density", c.fault_acc_noise_density);
  s.get("hold_scale_after_fault", c.hold_scale_after_fault);
  if (c.false_alarm_probability >= 1.0) {
    throw ConfigError(s.where("false_alarm_probability") + ": must be < 1");
  }
  if (c.clear_probability >= 1.0 || c.clear_probability <= c.false_alarm_probability) {
    throw ConfigError(s.where("clear_probability") +
                      ": must be < 1 and above false_alarm_probability (hysteresis)");
  }
  return c;
}

AccelerometerFaultMonitor::AccelerometerFaultMonitor(const AccFaultConfig& config)
    : config_(config) {}

double AccelerometerFaultMonitor::declare_threshold() const {
  return -2.0 * std::log(config_.false_alarm_probability);
}
double AccelerometerFaultMonitor::clear_threshold() const {
  return -2.0 * std::log(config_.clear_probability);
}

bool AccelerometerFaultMonitor::add(TimeNs t_ns, const Eigen::Vector2d& innovation_mps,
                                    double variance_m2ps2) {
  if (!innovation_mps.allFinite() || !std::isfinite(variance_m2ps2) || variance_m2ps2 <= 0.0) {
    throw InputError("AccelerometerFaultMonitor: non-finite innovation or variance ≤ 0 (t = " +
                     std::to_string(t_ns) + " ns)");
  }
  if (counts_.tested == 0) first_t_ns_ = t_ns;
  full_window_ = t_ns - first_t_ns_ >= s_to_ns(config_.window_s);
  window_.push_back({t_ns, innovation_mps / variance_m2ps2, 1.0 / variance_m2ps2});
  while (!window_.empty() && window_.front().t_ns <= t_ns - s_to_ns(config_.window_s)) {
    window_.pop_front();
  }
  // GLR of a constant mean shift over the window: T = |Σν/s²|² / Σ1/s² (= μ̂ᵀμ̂·Σ1/s²).
  Eigen::Vector2d sum_weighted = Eigen::Vector2d::Zero();
  double sum_weight = 0.0;
  for (const Entry& e : window_) {
    sum_weighted += e.weighted;
    sum_weight += e.weight;
  }
  statistic_ = sum_weighted.squaredNorm() / sum_weight;
  ++counts_.tested;
  counts_.max_statistic = std::max(counts_.max_statistic, statistic_);
  if (!fault_ && statistic_ > declare_threshold()) {
    fault_ = true;
    ++counts_.onsets;
    if (counts_.first_onset_ns == 0) counts_.first_onset_ns = t_ns;
  } else if (fault_ && statistic_ < clear_threshold()) {
    fault_ = false;
  }
  if (fault_) ++counts_.in_fault;
  return fault_;
}

}  // namespace lpvimo

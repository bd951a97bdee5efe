#include "lpvimo/aiding/flow_gate.hpp"

#include <cmath>

#include "lpvimo/io/config_reader.hpp"
#include "positive_key.hpp"

namespace lpvimo {

FlowGateConfig FlowGateConfig::load(const ConfigReader& s) {
  FlowGateConfig c;
  read_non_negative(s, "min_quality", c.min_quality);
  if (c.min_quality > 255) throw ConfigError(s.where("min_quality") + ": must be ≤ 255");
  read_positive(s, "max_flow_radps", c.max_flow_radps);
  read_positive(s, "max_speed_mps", c.max_speed_mps);
  read_positive(s, "min_distance_m", c.min_distance_m);
  read_positive(s, "max_distance_m", c.max_distance_m);
  read_positive(s, "max_tilt_deg", c.max_tilt_deg);
  if (c.max_tilt_deg > 90.0) throw ConfigError(s.where("max_tilt_deg") + ": must be ≤ 90");
  if (c.max_distance_m <= c.min_distance_m) {
    throw ConfigError(s.where("max_distance_m") + ": must be > min_distance_m");
  }
  return c;
}

const char* flow_gate_name(FlowGateReason reason) {
  switch (reason) {
    case FlowGateReason::kAccepted:
      return "accepted";
    case FlowGateReason::kQuality:
      return "quality";
    case FlowGateReason::kMagnitude:
      return "magnitude";
    case FlowGateReason::kDistance:
      return "distance";
    case FlowGateReason::kTilt:
      return "tilt";
  }
  return "unknown";
}

FlowGateReason FlowGate::evaluate(const FlowSample& s, double distance_m, double cos_to_down) {
  ++counts_.evaluated;
  FlowGateReason r = FlowGateReason::kAccepted;
  const bool finite = std::isfinite(s.flow_x_radps) && std::isfinite(s.flow_y_radps) &&
                      std::isfinite(s.v_x_mps) && std::isfinite(s.v_y_mps);
  const bool too_big = s.angular ? (std::abs(s.flow_x_radps) > config_.max_flow_radps ||
                                    std::abs(s.flow_y_radps) > config_.max_flow_radps)
                                 : std::hypot(s.v_x_mps, s.v_y_mps) > config_.max_speed_mps;
  if (s.quality < config_.min_quality) {
    r = FlowGateReason::kQuality;
    ++counts_.quality;
  } else if (!finite || too_big) {
    r = FlowGateReason::kMagnitude;
    ++counts_.magnitude;
  } else if (!(distance_m >= config_.min_distance_m && distance_m <= config_.max_distance_m)) {
    r = FlowGateReason::kDistance;
    ++counts_.distance;
  } else if (!(cos_to_down >= std::cos(config_.max_tilt_deg * M_PI / 180.0))) {
    r = FlowGateReason::kTilt;
    ++counts_.tilt;
  } else {
    ++counts_.accepted;
  }
  return r;
}

}  // namespace lpvimo

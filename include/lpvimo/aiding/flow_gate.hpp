// Validity gates for one optical-flow reading (docs/factors.md §6.3): the module's quality, the
// magnitude of the flow (PMW3901 saturates at a few rad/s) or of the velocity, the distance to
// the ground (the sensor cannot focus closer than ~8 cm and loses texture far away) and the tilt
// of the view axis. Each rejection reason is counted.
#pragma once

#include <cstddef>

#include "lpvimo/io/dataset.hpp"

namespace lpvimo {

class ConfigReader;

struct FlowGateConfig {
  int min_quality = 0;          ///< reject below this module quality (0–255)
  double max_flow_radps = 6.0;  ///< reject |flow_x| or |flow_y| above [rad/s] (angular mode)
  double max_speed_mps = 4.0;   ///< reject |v| above [m/s] (velocity mode)
  double min_distance_m = 0.1;  ///< reject a distance to the ground below [m]
  double max_distance_m = 4.0;  ///< … or above [m]
  double max_tilt_deg = 35.0;   ///< reject when the view axis is further than this from down
  /// Reads the keys above (optional); ConfigError for out-of-range values.
  static FlowGateConfig load(const ConfigReader& section);
};

enum class FlowGateReason { kAccepted, kQuality, kMagnitude, kDistance, kTilt };
/// "accepted", "quality", "magnitude", "distance", "tilt".
const char* flow_gate_name(FlowGateReason reason);

struct FlowGateCounts {
  std::size_t evaluated = 0, accepted = 0;
  std::size_t quality = 0, magnitude = 0, distance = 0, tilt = 0;
};

class FlowGate {
 public:
  explicit FlowGate(const FlowGateConfig& config) : config_(config) {}
  /// `distance_m`: distance to the ground along the view axis (module height or range);
  /// `cos_to_down`: cosine between the view axis and straight down at the current attitude.
  FlowGateReason evaluate(const FlowSample& sample, double distance_m, double cos_to_down);
  const FlowGateCounts& counts() const { return counts_; }

 private:
  FlowGateConfig config_;
  FlowGateCounts counts_;
};

}  // namespace lpvimo

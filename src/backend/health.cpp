#include "lpvimo/backend/health.hpp"

namespace lpvimo {

const char* to_string(SubsystemStatus status) {
  switch (status) {
    case SubsystemStatus::kUnused:
      return "unused";
    case SubsystemStatus::kOk:
      return "ok";
    case SubsystemStatus::kDegraded:
      return "degraded";
    case SubsystemStatus::kFailed:
      return "failed";
    case SubsystemStatus::kReinit:
      return "reinit";
  }
  return "unknown";
}

std::uint64_t SensorHealth::accounted() const {
  return used + superseded + skipped + pending + unprocessed + rejected_invalid + rejected_order +
         rejected_late + ignored + gated;
}

}  // namespace lpvimo

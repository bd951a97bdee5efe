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

}  // namespace lpvimo

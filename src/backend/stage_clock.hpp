// Wall-clock stage timing of the Estimator: read for the timing report only, never for control
// flow (results never depend on it).
#pragma once

#include <chrono>

namespace lpvimo {

using StageClock = std::chrono::steady_clock;

/// Milliseconds elapsed since t0.
inline double ms_since(StageClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - t0).count();
}

}  // namespace lpvimo

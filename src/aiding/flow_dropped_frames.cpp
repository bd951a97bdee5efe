#include "lpvimo/aiding/flow_dropped_frames.hpp"

#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

FlowDroppedFrames flow_dropped_frames(double gap_s, double frame_period_s, int max_frames) {
  if (!(frame_period_s > 0.0) || !std::isfinite(frame_period_s)) {
    throw InputError("flow_dropped_frames: frame period must be > 0");
  }
  if (!(gap_s >= 0.0) || !std::isfinite(gap_s)) {
    throw InputError("flow_dropped_frames: gap must be finite and >= 0, got " +
                     std::to_string(gap_s));
  }
  FlowDroppedFrames out;
  const long n = std::lround(gap_s / frame_period_s);
  if (n < 2 || n > max_frames) return out;
  out.frames = static_cast<int>(n);
  const double m_mean = 0.5 * (static_cast<double>(n) + 1.0);
  out.rate_gain = 1.0 / m_mean;
  out.relative_sigma = (static_cast<double>(n) - 1.0) / (m_mean * std::sqrt(12.0));
  return out;
}

}  // namespace lpvimo

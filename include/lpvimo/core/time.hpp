// Time: int64_t nanoseconds in every interface, doubles (seconds) only inside the math.
#pragma once

#include <cmath>
#include <cstdint>

namespace lpvimo {

/// A timestamp or duration in nanoseconds on the IMU clock.
using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSecond = 1'000'000'000;

/// The stamps the Estimator takes: |t| ≤ 2⁶² ns (±146 years around the clock's zero), so that
/// every difference of two stamps and every stamp plus a period or offset fits in an int64.
constexpr TimeNs kMaxAbsStampNs = TimeNs{1} << 62;
constexpr bool stamp_in_range(TimeNs t_ns) {
  return t_ns >= -kMaxAbsStampNs && t_ns <= kMaxAbsStampNs;
}

/// Nanoseconds → seconds.
constexpr double ns_to_s(TimeNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }

/// Seconds → nanoseconds, rounded to the nearest nanosecond.
inline TimeNs s_to_ns(double t_s) { return static_cast<TimeNs>(std::llround(t_s * 1e9)); }

}  // namespace lpvimo

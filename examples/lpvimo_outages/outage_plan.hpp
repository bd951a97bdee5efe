// The sensor outages of one lpvimo_outages run: drawn from its seed, or given on the command line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lpvimo::outages {

/// A stretch of simulated time in which a sensor's messages are withheld [s].
struct TimeWindow {
  double start_s = 0.0;
  double length_s = 0.0;
  double end_s() const { return start_s + length_s; }
  bool contains(double t_s) const { return t_s >= start_s && t_s < end_s(); }
};

struct OutagePlan {
  double duration_s = 0.0;
  std::vector<TimeWindow> imu;    ///< IMU samples withheld
  std::vector<TimeWindow> lidar;  ///< LiDAR scans withheld
};

/// Draws a plan from std::mt19937_64(seed), in this order: duration ~ U[20, 40] s (rounded to
/// 0.1 s); one or two IMU outages (p = ½ each), start ~ U[4, D − 4] s, length ~ U[0.2, 5] s;
/// with p = ½ one LiDAR drop of length ~ U[0.2, 5] s, which with p = ½ overlaps the first IMU
/// outage (start ~ U[imu start − length, imu end], not before 0.5 s) and else starts anywhere
/// in U[4, D − 4] s. Deterministic for a seed on one standard library.
OutagePlan draw_outage_plan(std::uint64_t seed);

/// Outages as the estimator meets them: windows sorted, and those that overlap or lie closer
/// than `min_gap_s` (too short for the stream to resume) merged into one.
std::vector<TimeWindow> merged(std::vector<TimeWindow> windows, double min_gap_s);

/// The plan with its windows cut to [0, duration_s] and the empty ones dropped.
OutagePlan clipped(OutagePlan plan);

/// "S,L;S,L" (start and length [s]) → windows. Throws InputError for anything else: a missing
/// number, a negative start, a length that is not positive.
std::vector<TimeWindow> parse_windows(const std::string& text, const std::string& option);

/// The inverse of parse_windows, with millisecond resolution ("" for none).
std::string format_windows(const std::vector<TimeWindow>& windows);

}  // namespace lpvimo::outages

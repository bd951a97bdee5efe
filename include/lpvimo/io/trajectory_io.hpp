// Trajectory files: TUM (`t tx ty tz qx qy qz qw`, t in seconds), KITTI (3×4 row-major pose per
// line, optional times file in seconds) and EuRoC/ASL CSV (`t_ns, px, py, pz, qw, qx, qy, qz,
// ...`). Stamps are parsed from their decimal text straight into integer nanoseconds, so no digit
// of a 10-digit epoch second is lost to a double.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "lpvimo/core/time.hpp"
#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo {

/// File layout of a trajectory; kAuto detects it from the first data line.
enum class TrajectoryFormat { kAuto, kTum, kKitti, kAsl };

/// "auto", "tum", "kitti", "asl" (also "euroc") → format; anything else is a ConfigError.
TrajectoryFormat parse_trajectory_format(std::string_view name);
/// Lower-case name of a format ("tum", ...).
std::string to_string(TrajectoryFormat format);

/// Detects the format from the first line that is neither empty nor a '#' comment:
/// commas → ASL, 12 numbers → KITTI, 8 numbers → TUM. InputError names file and line otherwise.
TrajectoryFormat detect_trajectory_format(const std::string& path);

/// Reads a trajectory. `kitti_times_path` (KITTI only) gives one stamp in seconds per pose.
/// Malformed input (wrong field count, non-numbers, non-finite values, zero quaternions, stamps
/// not strictly increasing) raises InputError naming the file and line. The name is the path.
PoseTrajectory read_trajectory(const std::string& path,
                               TrajectoryFormat format = TrajectoryFormat::kAuto,
                               const std::string& kitti_times_path = "");

/// Writes a trajectory in the given format (not kAuto). TUM and ASL need stamps; KITTI writes
/// the 3×4 block only. Numbers are written in shortest round-trip form, stamps exactly.
void write_trajectory(const std::string& path, const PoseTrajectory& trajectory,
                      TrajectoryFormat format);

/// Parses a decimal number (optional sign, fraction and exponent, e.g. "1403715273.2621429",
/// "1.036990e-01") as value·10^scale_pow10 rounded half away from zero to an integer; nullopt
/// when the text is not a number or the result does not fit in 64 bits. Seconds → ns: scale 9.
std::optional<std::int64_t> parse_scaled_decimal(std::string_view text, int scale_pow10);

/// Formats nanoseconds as seconds with exactly 9 decimals ("-0.000000001", "12.500000000").
std::string format_ns_as_seconds(TimeNs t_ns);

}  // namespace lpvimo

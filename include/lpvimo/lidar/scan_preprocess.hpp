// Scan clean-up before deskew and features: drops unusable returns (counted, never silent) and
// fills in the ring index from the elevation angle when the driver gave none.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo {

class ConfigReader;

/// Beam geometry and range gates of one LiDAR.
struct ScanPreprocessConfig {
  double min_range_m = 0.5;          ///< closer returns (the vehicle itself) are dropped
  double max_range_m = 150.0;        ///< farther returns are dropped
  int num_rings = 16;                ///< beams; used to derive `ring` when the scan has none
  double min_elevation_deg = -15.0;  ///< elevation of ring 0 [deg] (VLP-16 default)
  double max_elevation_deg = 15.0;   ///< elevation of ring num_rings−1 [deg]

  /// Reads the keys above (all optional); throws ConfigError on bad values.
  static ScanPreprocessConfig load(const ConfigReader& reader);
  /// Throws ConfigError when a value is out of range.
  void validate() const;
};

/// What happened to one scan's points: every dropped point is counted here.
struct ScanHealth {
  std::size_t input_points = 0;       ///< points received
  std::size_t kept_points = 0;        ///< points passed on
  std::size_t dropped_nonfinite = 0;  ///< NaN or infinite coordinates
  std::size_t dropped_origin = 0;     ///< exactly (0, 0, 0): missed returns
  std::size_t dropped_range = 0;      ///< outside [min_range_m, max_range_m]
  std::size_t dropped_bad_ring = 0;   ///< ring ≥ num_rings (given or derived)
  bool ring_from_elevation = false;   ///< the scan had no ring; it was derived from elevation
  bool time_missing = false;          ///< the scan had no per-point time: no deskew possible
  std::vector<std::string> warnings;  ///< human-readable notes the caller may log
};

/// Returns the usable points of `scan` (same stamp and flags; `has_ring` becomes true).
/// Fills `health` when given.
LidarScan preprocess_scan(const LidarScan& scan, const ScanPreprocessConfig& config,
                          ScanHealth* health = nullptr);

/// Ring index [0, num_rings) of a point from its elevation, assuming equally spaced beams;
/// −1 when the elevation lies more than half a beam spacing outside the configured span.
int ring_from_elevation(float x, float y, float z, const ScanPreprocessConfig& config);

}  // namespace lpvimo

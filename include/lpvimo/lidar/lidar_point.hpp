// lpvimo's own LiDAR point and scan types (no PCL in the public API; adapters convert).
#pragma once

#include <cstdint>
#include <vector>

#include "lpvimo/core/time.hpp"

namespace lpvimo {

/// One return in the LiDAR frame l.
struct LidarPoint {
  float x = 0.0f, y = 0.0f, z = 0.0f;  ///< position in the LiDAR frame [m]
  float intensity = 0.0f;              ///< sensor-specific reflectivity
  std::uint16_t ring = 0;              ///< beam index, 0 = lowest elevation
  float time = 0.0f;                   ///< seconds after the scan's stamp (sweep start)
};

/// One sweep. `t_ns` is the sweep start on the sensor's clock (the API applies the time offset).
struct LidarScan {
  TimeNs t_ns = 0;
  std::vector<LidarPoint> points;
  bool has_ring = true;  ///< false: `ring` is unknown (derive it from elevation)
  bool has_time = true;  ///< false: `time` is unknown (no deskew possible)
};

}  // namespace lpvimo

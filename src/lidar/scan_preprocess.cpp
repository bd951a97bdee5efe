#include "lpvimo/lidar/scan_preprocess.hpp"

#include <cmath>
#include <string>

#include "config_check.hpp"

namespace lpvimo {

ScanPreprocessConfig ScanPreprocessConfig::load(const ConfigReader& reader) {
  ScanPreprocessConfig c;
  reader.get("min_range_m", c.min_range_m);
  reader.get("max_range_m", c.max_range_m);
  reader.get("num_rings", c.num_rings);
  reader.get("min_elevation_deg", c.min_elevation_deg);
  reader.get("max_elevation_deg", c.max_elevation_deg);
  detail::validate_loaded(reader, c);
  return c;
}

void ScanPreprocessConfig::validate() const {
  if (!(min_range_m >= 0.0) || !(max_range_m > min_range_m)) {
    throw ConfigError("min_range_m must be >= 0 and < max_range_m");
  }
  if (num_rings < 1 || num_rings > 1024) throw ConfigError("num_rings must be in [1, 1024]");
  if (!(max_elevation_deg > min_elevation_deg) && num_rings > 1) {
    throw ConfigError("min_elevation_deg must be < max_elevation_deg");
  }
}

int ring_from_elevation(float x, float y, float z, const ScanPreprocessConfig& config) {
  if (config.num_rings == 1) return 0;
  const double elevation_deg =
      std::atan2(static_cast<double>(z), std::hypot(static_cast<double>(x), y)) * 180.0 / M_PI;
  const double spacing_deg =
      (config.max_elevation_deg - config.min_elevation_deg) / (config.num_rings - 1);
  const long ring = std::lround((elevation_deg - config.min_elevation_deg) / spacing_deg);
  if (ring < 0 || ring >= config.num_rings) return -1;
  return static_cast<int>(ring);
}

LidarScan preprocess_scan(const LidarScan& scan, const ScanPreprocessConfig& config,
                          ScanHealth* health) {
  ScanHealth h;
  h.input_points = scan.points.size();
  h.ring_from_elevation = !scan.has_ring;
  h.time_missing = !scan.has_time;
  LidarScan out;
  out.t_ns = scan.t_ns;
  out.has_ring = true;
  out.has_time = scan.has_time;
  out.points.reserve(scan.points.size());
  const double min_r2 = config.min_range_m * config.min_range_m;
  const double max_r2 = config.max_range_m * config.max_range_m;
  for (const LidarPoint& p : scan.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        (scan.has_time && !std::isfinite(p.time))) {
      ++h.dropped_nonfinite;
      continue;
    }
    if (p.x == 0.0f && p.y == 0.0f && p.z == 0.0f) {
      ++h.dropped_origin;
      continue;
    }
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (r2 < min_r2 || r2 > max_r2) {
      ++h.dropped_range;
      continue;
    }
    LidarPoint q = p;
    if (!scan.has_ring) {
      const int ring = ring_from_elevation(p.x, p.y, p.z, config);
      if (ring < 0) {
        ++h.dropped_bad_ring;
        continue;
      }
      q.ring = static_cast<std::uint16_t>(ring);
    } else if (p.ring >= config.num_rings) {
      ++h.dropped_bad_ring;
      continue;
    }
    if (!scan.has_time) q.time = 0.0f;
    out.points.push_back(q);
  }
  h.kept_points = out.points.size();
  const std::string stamp = " (scan t_ns=" + std::to_string(scan.t_ns) + ")";
  if (h.ring_from_elevation) {
    h.warnings.push_back("no ring field: ring derived from elevation assuming " +
                         std::to_string(config.num_rings) + " equally spaced beams" + stamp);
  }
  if (h.time_missing) {
    h.warnings.push_back("no per-point time: the scan cannot be deskewed" + stamp);
  }
  if (h.dropped_bad_ring > 0) {
    h.warnings.push_back(std::to_string(h.dropped_bad_ring) +
                         " points with a ring outside [0, num_rings) dropped" + stamp);
  }
  if (health) *health = std::move(h);
  return out;
}

}  // namespace lpvimo

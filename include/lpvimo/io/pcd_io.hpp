// Binary PCD (v0.7) scans with fields x y z intensity (float32), ring (uint16), time (float32),
// written and read without PCL. The reader is load_point_cloud (lidar/cloud_io.hpp): ASCII or
// binary data, any order of fields, unknown ones skipped, x y z required.
#pragma once

#include <string>

#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo {

/// Writes `scan.points` to `path` (binary PCD); throws InputError if the file cannot be written.
void write_pcd(const std::string& path, const LidarScan& scan);

/// Reads a PCD file into a scan with stamp `t_ns`; has_ring / has_time tell which fields were
/// present. Throws InputError naming the file on a malformed header, a field type it cannot
/// decode or truncated data.
LidarScan read_pcd(const std::string& path, TimeNs t_ns);

}  // namespace lpvimo

// Reading point clouds from PCD and PLY files into lpvimo's scan type.
#pragma once

#include <string>

#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo {

/// Loads a .pcd or .ply file (binary or ASCII). Fields: x y z (required); intensity or
/// scalar_intensity; ring; time or t (seconds; an integer t is an Ouster's nanoseconds). `has_ring`
/// / `has_time` say whether those were present. Throws InputError naming the file when it is
/// missing, unreadable or lacks x/y/z.
LidarScan load_point_cloud(const std::string& path);

}  // namespace lpvimo

// LOAM-style features (Zhang & Singh, RSS 2014, §V-A; LIO-SAM's variant): per ring, the local
// smoothness of the range profile splits points into sharp edges and flat surfaces, with
// occluded and beam-parallel points rejected and picks spread over sectors of each ring.
#pragma once

#include <cstddef>

#include "lpvimo/lidar/lidar_point.hpp"
#include "lpvimo/lidar/voxel_filter.hpp"

namespace lpvimo {

class ConfigReader;

/// Feature extraction settings (LIO-SAM defaults where it has them).
struct FeatureConfig {
  int half_window = 5;            ///< neighbours each side in the smoothness sum
  int sectors = 6;                ///< sectors per ring, each picks its own features
  int max_edges_per_sector = 20;  ///< sharpest points kept as edges per sector
  double edge_threshold = 1.0;    ///< smoothness above this may be an edge [m²]
  double plane_threshold = 0.1;   ///< smoothness below this is a plane point [m²]
  double occlusion_gap_m = 0.3;   ///< range jump between neighbours that marks occlusion
  double parallel_ratio = 0.02;   ///< range jump / range on both sides: beam ∥ surface
  double plane_voxel_m = 0.4;     ///< plane points are voxel-downsampled to this leaf
  int min_ring_points = 20;       ///< rings with fewer points give no features

  /// Reads the keys above (all optional); throws ConfigError on bad values.
  static FeatureConfig load(const ConfigReader& reader);
  /// Throws ConfigError when a value is out of range.
  void validate() const;
};

/// Edge and plane points of one scan, in the LiDAR frame at the scan stamp.
struct ScanFeatures {
  PointCloud3f edges;                 ///< sharp points (point-to-line residuals)
  PointCloud3f planes;                ///< flat points, voxel-downsampled (point-to-plane residuals)
  std::size_t rejected_occluded = 0;  ///< points marked unreliable by an occlusion
  std::size_t rejected_parallel = 0;  ///< points marked unreliable: beam nearly parallel to surface
};

/// Extracts features from a preprocessed scan (valid `ring` on every point). Points of a ring
/// are ordered by `time` when the scan has it, by azimuth otherwise.
ScanFeatures extract_features(const LidarScan& scan, int num_rings, const FeatureConfig& config);

}  // namespace lpvimo

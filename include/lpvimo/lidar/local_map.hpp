// The local map registration aligns against: keyframes' edge and plane features in the map
// frame, voxel-downsampled, each with a kd-tree. The map is made of the newest keyframes plus,
// when the path comes back, the stored keyframes nearest to the newest one (as LIO-SAM picks
// its surrounding keyframes), so that a revisit registers against what was mapped the first
// time instead of against a map that moved with the drift. Bounded in memory and time: at most
// `max_stored_keyframes` are kept (oldest forgotten first), at most `max_keyframes` make the
// map, and the map is rebuilt only when a keyframe is added.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/lidar/feature_extractor.hpp"
#include "lpvimo/lidar/point_kdtree.hpp"

namespace lpvimo {

class ConfigReader;

/// Local-map settings.
struct LocalMapConfig {
  int max_keyframes = 25;  ///< keyframes in the map at once
  /// The newest keyframes always in the map (capped by max_keyframes); the rest of the map are
  /// the stored keyframes nearest to the newest one. = max_keyframes: a purely recent map.
  int recent_keyframes = 10;
  int max_stored_keyframes = 1000;  ///< keyframes kept for revisits (oldest forgotten first)
  double radius_m = 50.0;           ///< only keyframes within this of the newest enter the map
  double edge_voxel_m = 0.2;        ///< map edge leaf size
  double plane_voxel_m = 0.4;       ///< map plane leaf size
  /// What stands for a map voxel: its centroid, or the measured point nearest it (docs/lidar.md).
  VoxelPoint voxel_point = VoxelPoint::kCentroid;
  double keyframe_distance_m = 1.0;  ///< is_new_keyframe(): translation since the last one
  double keyframe_angle_rad = 0.2;   ///< is_new_keyframe(): rotation since the last one
  /// Voxel grid fixed to the first keyframe (its position and the heading of its x axis, z up)
  /// instead of the map frame's axes, so that the map does not depend on the world frame's
  /// yaw and origin (ENU with a magnetometer, the first body pose without one).
  bool grid_at_first_keyframe = false;

  /// Reads the keys above (all optional); throws ConfigError on bad values.
  static LocalMapConfig load(const ConfigReader& reader);
  /// Throws ConfigError when a value is out of range.
  void validate() const;
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapConfig& config = LocalMapConfig());

  /// True when `T_m_l` is far enough from the newest keyframe to become a keyframe (or the map
  /// is empty).
  bool is_new_keyframe(const SE3& T_m_l) const;
  /// Adds a keyframe (its features in frame l, its pose T_m_l in the map frame), forgets the
  /// oldest stored one beyond max_stored_keyframes and rebuilds the map clouds and trees.
  void add_keyframe(const SE3& T_m_l, const ScanFeatures& features);

  const PointCloud3f& edges_m() const { return edges_m_; }    ///< map edge points [m]
  const PointCloud3f& planes_m() const { return planes_m_; }  ///< map plane points [m]
  const PointKdTree& edge_tree() const { return edge_tree_; }
  const PointKdTree& plane_tree() const { return plane_tree_; }
  /// Keyframes in the current map.
  std::size_t num_keyframes() const { return num_in_map_; }
  /// Keyframes stored for revisits (the map's candidates).
  std::size_t num_stored_keyframes() const { return keyframes_.size(); }
  /// Stored keyframes forgotten so far (beyond max_stored_keyframes).
  std::size_t forgotten_keyframes() const { return forgotten_; }
  /// How many keyframes of the current map are not among the recent ones (revisited).
  std::size_t revisited_keyframes() const { return revisited_; }

 private:
  struct Keyframe {
    SE3 T_m_l;
    ScanFeatures features;
  };
  /// How many of the newest stored keyframes always belong to the map.
  std::size_t recent_count() const;
  /// Indices of the keyframes that make the map (see the file comment).
  std::vector<std::size_t> select_keyframes() const;
  void rebuild();

  LocalMapConfig config_;
  SE3 T_m_grid_;  ///< voxel grid frame (identity unless grid_at_first_keyframe)
  std::deque<Keyframe> keyframes_;
  std::size_t forgotten_ = 0, num_in_map_ = 0, revisited_ = 0;
  PointCloud3f edges_m_, planes_m_;
  PointKdTree edge_tree_, plane_tree_;
};

}  // namespace lpvimo

// The local map registration aligns against: the recent keyframes within a radius, their edge
// and plane features in the map frame, voxel-downsampled, each with a kd-tree. Bounded in memory
// and time: at most `max_keyframes` keyframes are stored, older or distant ones are forgotten
// (LIO-SAM keeps every keyframe cloud forever), and the map is rebuilt only when a keyframe is
// added.
#pragma once

#include <cstddef>
#include <deque>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/lidar/feature_extractor.hpp"
#include "lpvimo/lidar/point_kdtree.hpp"

namespace lpvimo {

class ConfigReader;

/// Local-map settings.
struct LocalMapConfig {
  int max_keyframes = 25;            ///< keyframes kept (oldest forgotten first)
  double radius_m = 50.0;            ///< keyframes farther than this from the newest are dropped
  double edge_voxel_m = 0.2;         ///< map edge leaf size
  double plane_voxel_m = 0.4;        ///< map plane leaf size
  double keyframe_distance_m = 1.0;  ///< is_new_keyframe(): translation since the last one
  double keyframe_angle_rad = 0.2;   ///< is_new_keyframe(): rotation since the last one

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
  /// Adds a keyframe (its features in frame l, its pose T_m_l in the map frame), forgets what
  /// falls outside the bounds and rebuilds the map clouds and trees.
  void add_keyframe(const SE3& T_m_l, const ScanFeatures& features);

  const PointCloud3f& edges_m() const { return edges_m_; }    ///< map edge points [m]
  const PointCloud3f& planes_m() const { return planes_m_; }  ///< map plane points [m]
  const PointKdTree& edge_tree() const { return edge_tree_; }
  const PointKdTree& plane_tree() const { return plane_tree_; }
  std::size_t num_keyframes() const { return keyframes_.size(); }
  /// Keyframes forgotten so far (outside the radius or beyond max_keyframes).
  std::size_t forgotten_keyframes() const { return forgotten_; }

 private:
  struct Keyframe {
    SE3 T_m_l;
    ScanFeatures features;
  };
  void rebuild();

  LocalMapConfig config_;
  std::deque<Keyframe> keyframes_;
  std::size_t forgotten_ = 0;
  PointCloud3f edges_m_, planes_m_;
  PointKdTree edge_tree_, plane_tree_;
};

}  // namespace lpvimo

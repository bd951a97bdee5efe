// k-nearest-neighbour search over a fixed point set: a static kd-tree rebuilt with the local
// map (see point_kdtree.cpp for why not PCL's KdTreeFLANN).
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "lpvimo/lidar/voxel_filter.hpp"

namespace lpvimo {

class PointKdTree {
 public:
  PointKdTree();
  ~PointKdTree();
  PointKdTree(PointKdTree&&) noexcept;
  PointKdTree& operator=(PointKdTree&&) noexcept;

  /// Rebuilds the tree over `points` (copied). An empty set is allowed (searches find nothing).
  void build(const PointCloud3f& points);
  /// Indices and squared distances [m²] of the k nearest points within `max_sq_dist_m2` of the
  /// query, nearest first; fewer when fewer points lie within that radius.
  void knn(const Eigen::Vector3f& query, int k, std::vector<int>& indices,
           std::vector<float>& sq_dist_m2,
           float max_sq_dist_m2 = std::numeric_limits<float>::infinity()) const;
  /// Number of points in the tree.
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lpvimo

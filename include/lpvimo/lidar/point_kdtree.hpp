// k-nearest-neighbour search over a fixed point set (PCL's FLANN kd-tree behind a pimpl, so no
// PCL header reaches the public API).
#pragma once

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
  /// Indices and squared distances [m²] of the k nearest points, nearest first; fewer when the
  /// tree holds fewer than k points.
  void knn(const Eigen::Vector3f& query, int k, std::vector<int>& indices,
           std::vector<float>& sq_dist_m2) const;
  /// Number of points in the tree.
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lpvimo

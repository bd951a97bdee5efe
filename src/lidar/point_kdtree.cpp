// The only translation unit that includes PCL's kd-tree.
#include "lpvimo/lidar/point_kdtree.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lpvimo {

struct PointKdTree::Impl {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  std::size_t size = 0;
};

PointKdTree::PointKdTree() : impl_(std::make_unique<Impl>()) {}
PointKdTree::~PointKdTree() = default;
PointKdTree::PointKdTree(PointKdTree&&) noexcept = default;
PointKdTree& PointKdTree::operator=(PointKdTree&&) noexcept = default;

void PointKdTree::build(const PointCloud3f& points) {
  impl_ = std::make_unique<Impl>();
  impl_->size = points.size();
  if (points.empty()) return;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].getVector3fMap() = points[i];
  }
  impl_->tree.setSortedResults(true);
  impl_->tree.setInputCloud(cloud);
}

void PointKdTree::knn(const Eigen::Vector3f& query, int k, std::vector<int>& indices,
                      std::vector<float>& sq_dist_m2) const {
  indices.clear();
  sq_dist_m2.clear();
  if (impl_->size == 0 || k <= 0) return;
  pcl::PointXYZ q;
  q.getVector3fMap() = query;
  const int kk = std::min<int>(k, static_cast<int>(impl_->size));
  indices.resize(static_cast<std::size_t>(kk));
  sq_dist_m2.resize(static_cast<std::size_t>(kk));
  const int found = impl_->tree.nearestKSearch(q, kk, indices, sq_dist_m2);
  indices.resize(static_cast<std::size_t>(std::max(found, 0)));
  sq_dist_m2.resize(indices.size());
}

std::size_t PointKdTree::size() const { return impl_->size; }

}  // namespace lpvimo

#include "lpvimo/lidar/voxel_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

// 21 bits per axis (±1,048,576 voxels), packed in one 64-bit key.
std::uint64_t voxel_key(const Eigen::Vector3f& p, float inv_leaf) {
  constexpr std::int64_t kOffset = 1 << 20;
  constexpr std::int64_t kMask = (1 << 21) - 1;
  auto axis = [&](float v) {
    const std::int64_t i = static_cast<std::int64_t>(std::floor(v * inv_leaf)) + kOffset;
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(i, 0, kMask));
  };
  return (axis(p.x()) << 42) | (axis(p.y()) << 21) | axis(p.z());
}

}  // namespace

PointCloud3f voxel_downsample(const PointCloud3f& points, double leaf_m,
                              VoxelPoint representative) {
  if (!(leaf_m > 0.0)) throw InputError("voxel_downsample: leaf_m must be > 0");
  const float inv_leaf = static_cast<float>(1.0 / leaf_m);
  std::unordered_map<std::uint64_t, std::size_t> slot_of_voxel;
  slot_of_voxel.reserve(points.size());
  std::vector<Eigen::Vector3d> sums;
  std::vector<int> counts;
  std::vector<std::size_t> slot_of_point;  // only for kNearestToCentroid's second pass
  if (representative == VoxelPoint::kNearestToCentroid) slot_of_point.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    const auto [it, inserted] = slot_of_voxel.try_emplace(voxel_key(p, inv_leaf), sums.size());
    if (inserted) {
      sums.push_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    sums[it->second] += p.cast<double>();
    ++counts[it->second];
    if (representative == VoxelPoint::kNearestToCentroid) slot_of_point.push_back(it->second);
  }
  std::vector<Eigen::Vector3d>& centroids = sums;
  for (std::size_t i = 0; i < sums.size(); ++i) centroids[i] /= counts[i];
  PointCloud3f out(sums.size());
  if (representative == VoxelPoint::kCentroid) {
    for (std::size_t i = 0; i < sums.size(); ++i) out[i] = centroids[i].cast<float>();
    return out;
  }
  // Second pass: the first point at the smallest distance to its voxel's centroid.
  std::vector<double> best(sums.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::size_t slot = slot_of_point[k];
    const double d2 = (points[k].cast<double>() - centroids[slot]).squaredNorm();
    if (d2 < best[slot]) {
      best[slot] = d2;
      out[slot] = points[k];
    }
  }
  return out;
}

}  // namespace lpvimo

#include "lpvimo/lidar/voxel_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

// A voxel's integer coordinates, compared in full: no range limit, so points far apart never
// share a voxel (a packed 64-bit key would have to clamp or wrap somewhere).
struct VoxelIndex {
  std::int64_t x, y, z;
  bool operator==(const VoxelIndex& o) const { return x == o.x && y == o.y && z == o.z; }
};

struct VoxelIndexHash {
  std::size_t operator()(const VoxelIndex& v) const {
    return static_cast<std::size_t>(v.x * 73856093LL ^ v.y * 19349663LL ^ v.z * 83492791LL);
  }
};

VoxelIndex voxel_index(const Eigen::Vector3f& p, float inv_leaf) {
  auto axis = [&](float v) {
    const float i = std::floor(v * inv_leaf);
    // Beyond ±2⁶² voxels the cast would be undefined (and NaN has no voxel at all).
    if (!(std::abs(i) < 4.6e18f)) {
      throw InputError("voxel_downsample: point coordinate " + message_number(v) +
                       " m has no voxel (non-finite or beyond range)");
    }
    return static_cast<std::int64_t>(i);
  };
  return {axis(p.x()), axis(p.y()), axis(p.z())};
}

}  // namespace

PointCloud3f voxel_downsample(const PointCloud3f& points, double leaf_m,
                              VoxelPoint representative) {
  if (!(leaf_m > 0.0)) throw InputError("voxel_downsample: leaf_m must be > 0");
  const float inv_leaf = static_cast<float>(1.0 / leaf_m);
  std::unordered_map<VoxelIndex, std::size_t, VoxelIndexHash> slot_of_voxel;
  slot_of_voxel.reserve(points.size());
  std::vector<Eigen::Vector3d> sums;
  std::vector<int> counts;
  std::vector<std::size_t> slot_of_point;  // only for kNearestToCentroid's second pass
  if (representative == VoxelPoint::kNearestToCentroid) slot_of_point.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    const auto [it, inserted] = slot_of_voxel.try_emplace(voxel_index(p, inv_leaf), sums.size());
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

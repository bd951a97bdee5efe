// Voxel-grid downsampling: one point (the centroid) per occupied cube of side `leaf_m`.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace lpvimo {

/// Points as float triples, the storage used by the feature clouds and the local map.
using PointCloud3f = std::vector<Eigen::Vector3f>;

/// Which point represents a voxel.
enum class VoxelPoint {
  kCentroid,  ///< the mean of its points (PCL's VoxelGrid)
  /// the measured point nearest that mean: always a point of the scene, never a mean of two
  /// surfaces that meet inside the voxel (a floor-wall corner's centroid lies on neither)
  kNearestToCentroid,
};

/// One point per occupied voxel of side `leaf_m` [m] (> 0), in the order the voxels are first
/// met. Deterministic.
PointCloud3f voxel_downsample(const PointCloud3f& points, double leaf_m,
                              VoxelPoint representative = VoxelPoint::kCentroid);

}  // namespace lpvimo

// Voxel-grid downsampling: one point (the centroid) per occupied cube of side `leaf_m`.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace lpvimo {

/// Points as float triples, the storage used by the feature clouds and the local map.
using PointCloud3f = std::vector<Eigen::Vector3f>;

/// Centroid of the points in each occupied voxel of side `leaf_m` [m] (> 0), in the order the
/// voxels are first met. Deterministic.
PointCloud3f voxel_downsample(const PointCloud3f& points, double leaf_m);

}  // namespace lpvimo

#include "lpvimo/lidar/cloud_alignment.hpp"

namespace lpvimo {
namespace {

ScanFeatures features_of(const LidarScan& scan, const CloudAlignmentConfig& config,
                         ScanHealth* health) {
  const LidarScan clean = preprocess_scan(scan, config.preprocess, health);
  return extract_features(clean, config.preprocess.num_rings, config.features);
}

}  // namespace

CloudAlignmentConfig pairwise_alignment_defaults() {
  CloudAlignmentConfig c;
  c.preprocess.num_rings = 32;
  c.preprocess.min_elevation_deg = -30.67;
  c.preprocess.max_elevation_deg = 10.67;
  c.features.plane_voxel_m = 0.2;
  c.map.plane_voxel_m = 0.1;
  c.map.edge_voxel_m = 0.1;
  c.registration.coarse_neighbor_distance_m = 3.0;
  c.registration.neighbor_distance_m = 0.5;
  c.registration.max_iterations = 50;
  return c;
}

AlignmentTarget::AlignmentTarget(const LidarScan& target, const CloudAlignmentConfig& config)
    : map_(config.map) {
  map_.add_keyframe(SE3::identity(), features_of(target, config, &health_));
}

ScanFeatures prepare_alignment_source(const LidarScan& source, const CloudAlignmentConfig& config,
                                      ScanHealth* health) {
  return features_of(source, config, health);
}

RegistrationResult align_clouds(const ScanFeatures& source, const AlignmentTarget& target,
                                const SE3& T_target_source_guess,
                                const CloudAlignmentConfig& config) {
  return register_scan(source, target.map(), T_target_source_guess, config.registration);
}

}  // namespace lpvimo

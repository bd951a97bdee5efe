// Pairwise alignment of two clouds (what lpvimo_register does): preprocess both, extract
// features, build a one-keyframe local map from the target and register the source to it.
#pragma once

#include "lpvimo/lidar/feature_extractor.hpp"
#include "lpvimo/lidar/local_map.hpp"
#include "lpvimo/lidar/scan_preprocess.hpp"
#include "lpvimo/lidar/scan_registration.hpp"

namespace lpvimo {

/// Settings of the whole pairwise pipeline.
struct CloudAlignmentConfig {
  ScanPreprocessConfig preprocess;
  FeatureConfig features;
  LocalMapConfig map;
  RegistrationConfig registration;
};

/// Defaults for aligning two full scans of an HDL-32E-like sensor (the real pair in
/// ../shared/data/lidar): 32 beams over [−30.67°, +10.67°], denser plane features than for
/// scan-to-map odometry, and a wide coarse gate for guesses off by up to 0.5 m / 10°.
CloudAlignmentConfig pairwise_alignment_defaults();

/// A target prepared once, for aligning many sources (or one source from many guesses).
class AlignmentTarget {
 public:
  AlignmentTarget(const LidarScan& target, const CloudAlignmentConfig& config);
  const LocalMap& map() const { return map_; }
  const ScanHealth& health() const { return health_; }

 private:
  LocalMap map_;
  ScanHealth health_;
};

/// The source's features, as registration consumes them.
ScanFeatures prepare_alignment_source(const LidarScan& source, const CloudAlignmentConfig& config,
                                      ScanHealth* health = nullptr);

/// T_target_source from the guess `T_target_source_guess` (registration's T_m_l).
RegistrationResult align_clouds(const ScanFeatures& source, const AlignmentTarget& target,
                                const SE3& T_target_source_guess,
                                const CloudAlignmentConfig& config);

}  // namespace lpvimo

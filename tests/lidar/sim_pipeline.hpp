// Test-local helpers shared by the registration tests and bench_lidar.cpp: simulated scans in a
// scene, their features, and a local map built from them.
#pragma once

#include "lpvimo/lidar/feature_extractor.hpp"
#include "lpvimo/lidar/local_map.hpp"
#include "lpvimo/lidar/scan_preprocess.hpp"
#include "ray_caster.hpp"

namespace lpvimo::test {

/// Features of a static scan from pose T_w_l (preprocessing with the beam pattern's geometry).
inline ScanFeatures static_scan_features(const SimScene& scene, const BeamPattern& beams,
                                         const SE3& T_w_l, double noise_m = 0.0,
                                         unsigned seed = 1) {
  const SimScan sim = simulate_scan(
      scene, beams, [&](double) { return T_w_l; }, 0, noise_m, seed);
  ScanPreprocessConfig pre;
  pre.num_rings = beams.rings;
  pre.min_elevation_deg = beams.min_elevation_deg;
  pre.max_elevation_deg = beams.max_elevation_deg;
  return extract_features(preprocess_scan(sim.scan, pre), beams.rings, FeatureConfig());
}

/// A local map of keyframes at the given poses (true poses: the map frame is the world).
inline LocalMap map_from_poses(const SimScene& scene, const BeamPattern& beams,
                               const std::vector<SE3>& T_w_l, double noise_m = 0.0) {
  LocalMap map;
  unsigned seed = 100;
  for (const SE3& T : T_w_l)
    map.add_keyframe(T, static_scan_features(scene, beams, T, noise_m, ++seed));
  return map;
}

}  // namespace lpvimo::test

// LiDAR front-end timings on a simulated VLP-16 scan (16 × 1800 = 28,800 points) in the test
// hall, against a warm local map of five keyframes. Run:
//   ./build/bench/lpvimo_bench --benchmark_filter=BM_Lidar
#include <benchmark/benchmark.h>

#include "../tests/lidar/sim_pipeline.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/lidar/deskew.hpp"
#include "lpvimo/lidar/scan_registration.hpp"

namespace lpvimo {
namespace {

struct LidarBenchSetup {
  test::SimScene scene = test::room_scene();
  test::BeamPattern beams = test::vlp16();
  Eigen::Vector3d omega_b{0.0, 0.0, 0.8};  // rad/s
  Eigen::Vector3d v_b{2.0, 0.3, 0.0};      // m/s
  SE3 T_w_l{rotation_from_rpy(0.01, -0.02, 0.4), Eigen::Vector3d(2.6, 0.4, 0.0)};
  SE3 guess{T_w_l.rotation() * rotation_from_rpy(0.0, 0.0, 0.01),
            T_w_l.translation() + Eigen::Vector3d(0.05, -0.03, 0.01)};  // IMU-quality prior
  LidarScan raw_scan;
  LocalMap map;

  LidarBenchSetup() {
    raw_scan =
        test::simulate_scan(scene, beams, test::constant_twist(T_w_l, omega_b, v_b), 0, 0.01, 5)
            .scan;
    std::vector<SE3> keyframes;
    for (int k = 0; k < 5; ++k) {
      keyframes.emplace_back(rotation_from_rpy(0, 0, 0.1 * k),
                             Eigen::Vector3d(0.5 * k, 0.1 * k, 0));
    }
    map = test::map_from_poses(scene, beams, keyframes, 0.01);
  }
  ScanPreprocessConfig preprocess() const { return ScanPreprocessConfig(); }
  ScanFeatures features() const {
    LidarScan scan = preprocess_scan(raw_scan, preprocess());
    deskew_scan(scan, ConstantTwistMotion(omega_b, v_b), SE3::identity());
    return extract_features(scan, beams.rings, FeatureConfig());
  }
};

const LidarBenchSetup& setup() {
  static const LidarBenchSetup s;
  return s;
}

// Deskew + features + registration: the per-scan cost of the front end.
void BM_LidarScanPipeline(benchmark::State& state) {
  const LidarBenchSetup& s = setup();
  const ConstantTwistMotion motion(s.omega_b, s.v_b);
  RegistrationResult r;
  for (auto _ : state) {
    LidarScan scan = preprocess_scan(s.raw_scan, s.preprocess());
    deskew_scan(scan, motion, SE3::identity());
    const ScanFeatures f = extract_features(scan, s.beams.rings, FeatureConfig());
    r = register_scan(f, s.map, s.guess, RegistrationConfig());
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(s.raw_scan.points.size());
  state.counters["iterations"] = r.iterations;
  state.counters["searches"] = r.correspondence_searches;
  state.counters["err_cm"] = 100.0 * (r.T_m_l.translation() - s.T_w_l.translation()).norm();
}
BENCHMARK(BM_LidarScanPipeline)->Unit(benchmark::kMillisecond);

void BM_LidarPreprocessDeskew(benchmark::State& state) {
  const LidarBenchSetup& s = setup();
  const ConstantTwistMotion motion(s.omega_b, s.v_b);
  for (auto _ : state) {
    LidarScan scan = preprocess_scan(s.raw_scan, s.preprocess());
    benchmark::DoNotOptimize(deskew_scan(scan, motion, SE3::identity()));
  }
}
BENCHMARK(BM_LidarPreprocessDeskew)->Unit(benchmark::kMillisecond);

void BM_LidarFeatures(benchmark::State& state) {
  const LidarBenchSetup& s = setup();
  const LidarScan scan = preprocess_scan(s.raw_scan, s.preprocess());
  ScanFeatures f;
  for (auto _ : state) {
    f = extract_features(scan, s.beams.rings, FeatureConfig());
    benchmark::DoNotOptimize(f);
  }
  state.counters["edges"] = static_cast<double>(f.edges.size());
  state.counters["planes"] = static_cast<double>(f.planes.size());
}
BENCHMARK(BM_LidarFeatures)->Unit(benchmark::kMillisecond);

void BM_LidarRegistration(benchmark::State& state) {
  const LidarBenchSetup& s = setup();
  const ScanFeatures f = s.features();
  for (auto _ : state)
    benchmark::DoNotOptimize(register_scan(f, s.map, s.guess, RegistrationConfig()));
  state.counters["map_points"] =
      static_cast<double>(s.map.planes_m().size() + s.map.edges_m().size());
}
BENCHMARK(BM_LidarRegistration)->Unit(benchmark::kMillisecond);

// Adding a keyframe rebuilds the map and its trees (not per scan: once per keyframe).
// Argument 0: voxel centroids (default), 1: the measured point nearest each centroid. The map
// holds (and stores) five keyframes, so every iteration rebuilds the same size of map.
void BM_LidarAddKeyframe(benchmark::State& state) {
  const LidarBenchSetup& s = setup();
  const ScanFeatures f = s.features();
  LocalMapConfig config;
  config.max_keyframes = config.recent_keyframes = config.max_stored_keyframes = 5;
  config.voxel_point = state.range(0) ? VoxelPoint::kNearestToCentroid : VoxelPoint::kCentroid;
  LocalMap map(config);
  for (int k = 0; k < 5; ++k) map.add_keyframe(s.T_w_l, f);
  for (auto _ : state) map.add_keyframe(s.T_w_l, f);
}
BENCHMARK(BM_LidarAddKeyframe)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lpvimo

#include "lpvimo/lidar/feature_extractor.hpp"

#include <gtest/gtest.h>

#include "lpvimo/lidar/scan_preprocess.hpp"
#include "ray_caster.hpp"

namespace lpvimo {
namespace {

// Distance of p to the nearest of a box's 12 edges.
double distance_to_box_edges(const Eigen::Vector3d& p, const test::SimBox& b) {
  double best = 1e9;
  for (int axis = 0; axis < 3; ++axis) {
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    for (double ci : {b.lo[i], b.hi[i]}) {
      for (double cj : {b.lo[j], b.hi[j]}) {
        Eigen::Vector3d q = p;
        q[axis] = std::clamp(p[axis], b.lo[axis], b.hi[axis]);
        q[i] = ci;
        q[j] = cj;
        best = std::min(best, (p - q).norm());
      }
    }
  }
  return best;
}

class Features : public ::testing::Test {
 protected:
  // A box hall without pillars (every true edge is a box edge) and a long low wall 1 m beside
  // the sensor, seen at grazing angles towards its ends.
  test::SimScene scene() const {
    test::SimScene s = test::room_scene();
    s.cylinders.clear();
    s.boxes.push_back({{-20, 1.5, -1.5}, {15, 1.7, -0.5}});
    return s;
  }
  SE3 pose() const { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0.5, 0.0)); }
  ScanFeatures extract(const LidarScan& scan) const {
    return extract_features(preprocess_scan(scan, ScanPreprocessConfig()), 16, FeatureConfig());
  }
};

TEST_F(Features, EdgesLieOnGeometricEdgesAndUnreliablePointsAreRejected) {
  const test::SimScene s = scene();
  const test::SimScan sim = test::simulate_scan(s, test::vlp16(), [&](double) { return pose(); });
  const ScanFeatures f = extract(sim.scan);
  ASSERT_GT(f.edges.size(), 20u);
  ASSERT_GT(f.planes.size(), 500u);
  std::size_t near_edge = 0;
  for (const Eigen::Vector3f& e : f.edges) {
    const Eigen::Vector3d p_w = pose() * e.cast<double>();
    double d = 1e9;
    for (const test::SimBox& b : s.boxes) d = std::min(d, distance_to_box_edges(p_w, b));
    near_edge += d < 0.3;
  }
  EXPECT_GT(static_cast<double>(near_edge), 0.9 * f.edges.size());
  EXPECT_GT(f.rejected_occluded, 0u);  // the boxes occlude the walls
  EXPECT_GT(f.rejected_parallel, 0u);  // the floor far away is hit at grazing angles
  // Planes are voxel-downsampled: no two closer than the leaf along every axis.
  EXPECT_LT(f.planes.size(), sim.scan.points.size() / 3);
}

TEST_F(Features, EdgesAreSpreadAcrossSectors) {
  const test::SimScan sim =
      test::simulate_scan(scene(), test::vlp16(), [&](double) { return pose(); });
  const ScanFeatures f = extract(sim.scan);
  FeatureConfig cfg;
  // At most max_edges_per_sector per sector and ring: the cap bounds the total.
  EXPECT_LE(f.edges.size(), static_cast<std::size_t>(16 * cfg.sectors * cfg.max_edges_per_sector));
  int quadrants[4] = {0, 0, 0, 0};
  for (const Eigen::Vector3f& e : f.edges) {
    quadrants[(e.x() >= 0 ? 0 : 1) + (e.y() >= 0 ? 0 : 2)]++;
  }
  for (int q : quadrants) EXPECT_GT(q, 0);
}

TEST_F(Features, TimeLessScanIsOrderedByAzimuth) {
  test::SimScan sim = test::simulate_scan(scene(), test::vlp16(), [&](double) { return pose(); });
  const ScanFeatures with_time = extract(sim.scan);
  sim.scan.has_time = false;
  std::reverse(sim.scan.points.begin(), sim.scan.points.end());  // order must not matter
  const ScanFeatures without_time = extract(sim.scan);
  EXPECT_NEAR(static_cast<double>(without_time.edges.size()), with_time.edges.size(),
              0.1 * with_time.edges.size());
  EXPECT_NEAR(static_cast<double>(without_time.planes.size()), with_time.planes.size(),
              0.05 * with_time.planes.size());
}

}  // namespace
}  // namespace lpvimo

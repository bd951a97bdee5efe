#include "lpvimo/lidar/local_map.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {

ScanFeatures grid_features() {
  ScanFeatures f;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) f.planes.emplace_back(0.1f * i, 0.1f * j, -1.5f);
  }
  for (int k = 0; k < 10; ++k) f.edges.emplace_back(2.0f, 1.0f, 0.2f * k);
  return f;
}

SE3 at_x(double x) { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 0)); }

TEST(LocalMap, KeepsAtMostMaxKeyframes) {
  LocalMapConfig cfg;
  cfg.max_keyframes = 3;
  LocalMap map(cfg);
  for (int k = 0; k < 10; ++k) map.add_keyframe(at_x(0.5 * k), grid_features());
  EXPECT_EQ(map.num_keyframes(), 3u);
  EXPECT_EQ(map.num_stored_keyframes(), 10u);  // kept for revisits
  EXPECT_EQ(map.forgotten_keyframes(), 0u);
  // The map holds only the last three keyframes' points (x from 3.5 m on).
  for (const Eigen::Vector3f& p : map.planes_m()) EXPECT_GE(p.x(), 3.5f - 0.3f);
  EXPECT_EQ(map.plane_tree().size(), map.planes_m().size());
  EXPECT_EQ(map.edge_tree().size(), map.edges_m().size());
}

TEST(LocalMap, ForgetsKeyframesOutsideTheRadius) {
  LocalMapConfig cfg;
  cfg.radius_m = 10.0;
  LocalMap map(cfg);
  map.add_keyframe(at_x(0), grid_features());
  map.add_keyframe(at_x(5), grid_features());
  map.add_keyframe(at_x(12), grid_features());
  EXPECT_EQ(map.num_keyframes(), 2u);
  EXPECT_EQ(map.num_stored_keyframes(), 3u);
}

TEST(LocalMap, StorageIsBounded) {
  LocalMapConfig cfg;
  cfg.max_keyframes = 3;
  cfg.max_stored_keyframes = 5;
  LocalMap map(cfg);
  for (int k = 0; k < 12; ++k) map.add_keyframe(at_x(0.5 * k), grid_features());
  EXPECT_EQ(map.num_stored_keyframes(), 5u);
  EXPECT_EQ(map.forgotten_keyframes(), 7u);
  EXPECT_EQ(map.num_keyframes(), 3u);
}

TEST(LocalMap, ARevisitUsesTheKeyframesMappedThereBefore) {
  // Out along x to 20 m and back to 0.5 m: with 4 recent keyframes and room for 8, the map at
  // the end also holds the first pass's keyframes nearest to the newest (x = 0, 1, ...).
  LocalMapConfig cfg;
  cfg.max_keyframes = 8;
  cfg.recent_keyframes = 4;
  LocalMap map(cfg);
  for (int k = 0; k <= 20; ++k) map.add_keyframe(at_x(k), grid_features());
  for (int k = 19; k >= 0; --k) map.add_keyframe(at_x(k + 0.5), grid_features());
  EXPECT_EQ(map.num_keyframes(), 8u);
  EXPECT_EQ(map.revisited_keyframes(), 4u);
  float min_x = 1e9f;
  for (const Eigen::Vector3f& p : map.planes_m()) min_x = std::min(min_x, p.x());
  EXPECT_LT(min_x, 0.3f);  // the first keyframe's grid (x from 0) is in the map again
  // A purely recent map (recent = max) holds only the last 8 keyframes of the way back.
  cfg.recent_keyframes = cfg.max_keyframes;
  LocalMap recent(cfg);
  for (int k = 0; k <= 20; ++k) recent.add_keyframe(at_x(k), grid_features());
  for (int k = 19; k >= 0; --k) recent.add_keyframe(at_x(k + 0.5), grid_features());
  EXPECT_EQ(recent.revisited_keyframes(), 0u);
}

TEST(LocalMap, VoxelGridBoundsTheMapSize) {
  LocalMapConfig cfg;
  cfg.plane_voxel_m = 0.4;
  LocalMap map(cfg);
  for (int k = 0; k < 5; ++k) map.add_keyframe(at_x(0.01 * k), grid_features());  // same place
  // 2 m × 2 m of plane points at a 0.4 m leaf: about 25-36 voxels whatever the keyframe count.
  EXPECT_LE(map.planes_m().size(), 36u);
  EXPECT_GE(map.planes_m().size(), 25u);
  std::vector<int> idx;
  std::vector<float> d2;
  map.plane_tree().knn(Eigen::Vector3f(1, 1, -1.5), 5, idx, d2);
  ASSERT_EQ(idx.size(), 5u);
  EXPECT_TRUE(std::is_sorted(d2.begin(), d2.end()));
}

// The same keyframes in two world frames that differ by a yaw and an offset: with the grid at
// the first keyframe the two maps are the same up to that transform; with the grid on the world
// axes they are not (the voxels cut the points differently).
TEST(LocalMap, GridAtTheFirstKeyframeMakesTheMapIndependentOfTheWorldFrame) {
  const SE3 T_w2_w1(Eigen::Matrix3d(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())),
                    Eigen::Vector3d(3.3, -1.7, 0.0));
  const auto map_pair = [&](bool grid_at_first) {
    LocalMapConfig cfg;
    cfg.grid_at_first_keyframe = grid_at_first;
    LocalMap a(cfg), b(cfg);
    for (int k = 0; k < 4; ++k) {
      const SE3 T_w1_l(Eigen::Matrix3d(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ())),
                       Eigen::Vector3d(0.37 * k, 0.11 * k, 0.0));
      a.add_keyframe(T_w1_l, grid_features());
      b.add_keyframe(T_w2_w1 * T_w1_l, grid_features());
    }
    double worst = 0.0;  // largest distance from a point of b to the transformed a
    const PointCloud3f& pa = a.planes_m();
    const PointCloud3f& pb = b.planes_m();
    if (pa.size() != pb.size()) return std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3f& q : pb) {
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3f& p : pa) {
        best = std::min(best, ((T_w2_w1 * p.cast<double>()) - q.cast<double>()).norm());
      }
      worst = std::max(worst, best);
    }
    return worst;
  };
  EXPECT_LT(map_pair(true), 1e-4);
  EXPECT_GT(map_pair(false), 1e-3);
}

TEST(LocalMap, KeyframeSelection) {
  LocalMap map;
  EXPECT_TRUE(map.is_new_keyframe(at_x(0)));
  map.add_keyframe(at_x(0), grid_features());
  EXPECT_FALSE(map.is_new_keyframe(at_x(0.5)));
  EXPECT_TRUE(map.is_new_keyframe(at_x(1.5)));
  EXPECT_TRUE(map.is_new_keyframe(SE3(rotation_from_rpy(0, 0, 0.3), Eigen::Vector3d::Zero())));
}

TEST(LocalMap, RejectsBadConfig) {
  LocalMapConfig cfg;
  cfg.max_keyframes = 0;
  EXPECT_THROW(LocalMap{cfg}, ConfigError);
}

TEST(LocalMap, VoxelPointIsConfigurable) {
  EXPECT_EQ(LocalMapConfig::load(ConfigReader::from_string("{}", "t")).voxel_point,
            VoxelPoint::kCentroid);
  EXPECT_EQ(
      LocalMapConfig::load(ConfigReader::from_string("voxel_point: nearest", "t")).voxel_point,
      VoxelPoint::kNearestToCentroid);
  EXPECT_THROW(LocalMapConfig::load(ConfigReader::from_string("voxel_point: median", "t")),
               ConfigError);
}

}  // namespace
}  // namespace lpvimo

#include "lpvimo/adapters/pcl_lidar.hpp"

#include <gtest/gtest.h>
#include <pcl/point_types.h>

namespace lpvimo {
namespace {

// A driver point type with ring and time, like velodyne_pointcloud::PointXYZIRT.
struct PointXYZIRT {
  PCL_ADD_POINT4D;
  float intensity;
  std::uint16_t ring;
  float time;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

TEST(PclAdapter, DriverTypeKeepsRingAndTime) {
  pcl::PointCloud<PointXYZIRT> cloud;
  PointXYZIRT p;
  p.x = 1.0f;
  p.y = 2.0f;
  p.z = 3.0f;
  p.intensity = 7.0f;
  p.ring = 5;
  p.time = 0.05f;
  cloud.push_back(p);
  const LidarScan scan = adapters::from_pcl(cloud, 123);
  EXPECT_EQ(scan.t_ns, 123);
  EXPECT_TRUE(scan.has_ring && scan.has_time);
  ASSERT_EQ(scan.points.size(), 1u);
  EXPECT_EQ(scan.points[0].ring, 5);
  EXPECT_EQ(scan.points[0].time, 0.05f);
  const auto back = adapters::to_pcl<PointXYZIRT>(scan);
  EXPECT_EQ(back[0].y, 2.0f);
  EXPECT_EQ(back[0].ring, 5);
}

TEST(PclAdapter, PlainTypeHasNoRingOrTime) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  pcl::PointXYZI p;
  p.x = 4.0f;
  p.intensity = 9.0f;
  cloud.push_back(p);
  const LidarScan scan = adapters::from_pcl(cloud, 0);
  EXPECT_FALSE(scan.has_ring);
  EXPECT_FALSE(scan.has_time);
  EXPECT_EQ(scan.points[0].intensity, 9.0f);
  EXPECT_EQ(adapters::to_pcl<pcl::PointXYZ>(scan)[0].x, 4.0f);
}

}  // namespace
}  // namespace lpvimo

// Optional adapter between pcl::PointCloud<PointT> and lpvimo::LidarScan. Header-only and
// included by choice: it is the only lpvimo header that needs PCL (headers only, no PCL library).
// Fields are found by member name, so driver point types such as Velodyne's PointXYZIRT
// (x, y, z, intensity, ring, time) convert without registration; a type without `ring` or `time`
// gives has_ring / has_time = false, which the LiDAR front end handles (see docs/lidar.md).
#pragma once

#include <pcl/point_cloud.h>

#include <type_traits>
#include <utility>

#include "lpvimo/lidar/lidar_point.hpp"

namespace lpvimo::adapters {
namespace detail {
template <typename P, typename = void>
struct has_intensity : std::false_type {};
template <typename P>
struct has_intensity<P, std::void_t<decltype(std::declval<P&>().intensity)>> : std::true_type {};
template <typename P, typename = void>
struct has_ring : std::false_type {};
template <typename P>
struct has_ring<P, std::void_t<decltype(std::declval<P&>().ring)>> : std::true_type {};
template <typename P, typename = void>
struct has_time : std::false_type {};
template <typename P>
struct has_time<P, std::void_t<decltype(std::declval<P&>().time)>> : std::true_type {};
}  // namespace detail

/// A LidarScan stamped `t_ns` (sweep start) from a PCL cloud; `time` must be seconds after the
/// stamp (convert driver offsets before, e.g. Ouster's nanosecond `t`).
template <typename PointT>
LidarScan from_pcl(const pcl::PointCloud<PointT>& cloud, TimeNs t_ns) {
  LidarScan scan;
  scan.t_ns = t_ns;
  scan.has_ring = detail::has_ring<PointT>::value;
  scan.has_time = detail::has_time<PointT>::value;
  scan.points.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const PointT& in = cloud[i];
    LidarPoint& out = scan.points[i];
    out.x = in.x;
    out.y = in.y;
    out.z = in.z;
    if constexpr (detail::has_intensity<PointT>::value)
      out.intensity = static_cast<float>(in.intensity);
    if constexpr (detail::has_ring<PointT>::value) out.ring = static_cast<std::uint16_t>(in.ring);
    if constexpr (detail::has_time<PointT>::value) out.time = static_cast<float>(in.time);
  }
  return scan;
}

/// A PCL cloud of `scan` (fields the point type lacks are left out).
template <typename PointT>
pcl::PointCloud<PointT> to_pcl(const LidarScan& scan) {
  pcl::PointCloud<PointT> cloud;
  cloud.resize(scan.points.size());
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& in = scan.points[i];
    PointT& out = cloud[i];
    out.x = in.x;
    out.y = in.y;
    out.z = in.z;
    if constexpr (detail::has_intensity<PointT>::value) out.intensity = in.intensity;
    if constexpr (detail::has_ring<PointT>::value) out.ring = in.ring;
    if constexpr (detail::has_time<PointT>::value) out.time = in.time;
  }
  return cloud;
}

}  // namespace lpvimo::adapters

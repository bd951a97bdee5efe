// Test scenes for the IMU-outage placement and track (outage_placement.hpp, outage_track.hpp):
// a LiDAR front end whose map holds one keyframe, taken at the last good state before an outage.
#pragma once

#include "../lidar/ray_caster.hpp"
#include "lidar_frontend.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo::test {

constexpr TimeNs kBeforeNs = 1'000'000'000;  // the last good state

inline LidarFrontendConfig vlp16_frontend() {
  LidarFrontendConfig c;
  const BeamPattern beams = vlp16();
  c.preprocess.num_rings = beams.rings;
  c.preprocess.min_elevation_deg = beams.min_elevation_deg;
  c.preprocess.max_elevation_deg = beams.max_elevation_deg;
  return c;
}

// A scan of `scene` from T_w_b, without per-point times (no deskew: the scan is static).
inline LidarScan scan_of(const SimScene& scene, const SE3& T_w_b, TimeNs t_ns, unsigned seed) {
  LidarScan scan = simulate_scan(
                       scene, vlp16(), [&](double) { return T_w_b; }, t_ns, 0.01, seed)
                       .scan;
  scan.has_time = false;
  return scan;
}
inline LidarScan room_scan(const SE3& T_w_b, TimeNs t_ns, unsigned seed) {
  return scan_of(room_scene(), T_w_b, t_ns, seed);
}

// A bare 20 m × 12 m hall: seen from near its centre, turned by 180° it looks the same.
inline SimScene symmetric_hall() {
  SimScene s;
  s.boxes.push_back({{-10, -6, -1.5}, {10, 6, 4.5}});
  return s;
}

// The map of one scan at the last good state `before`: yaw 0.2 rad at the origin, 0.5 m/s
// along x.
struct MappedFrontend {
  LidarFrontend lidar{vlp16_frontend(), SE3(), PropagationParams()};
  NavState before;

  explicit MappedFrontend(const SimScene& scene = room_scene()) {
    before.t_ns = kBeforeNs;
    before.q_w_b = Eigen::Quaterniond(rotation_from_rpy(0.0, 0.0, 0.2));
    before.p_w_b = Eigen::Vector3d(0.0, 0.0, 0.0);
    before.v_w = Eigen::Vector3d(0.5, 0.0, 0.0);
    LidarHealth health;
    ScanTiming timing;
    const ScanFeatures first = lidar.features(scan_of(scene, before.T_w_b(), kBeforeNs, 3), 0.1,
                                              before, {}, health, timing);
    lidar.add_keyframe(before.T_w_b(), first);
  }
};

}  // namespace lpvimo::test

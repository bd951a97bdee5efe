#include "lpvimo/lidar/deskew.hpp"

#include <algorithm>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {

SE3 ConstantTwistMotion::T_start_t(double t_s) const {
  return SE3(quat_exp(omega_b_ * t_s), v_b_ * t_s);
}

DeskewStats deskew_scan(LidarScan& scan, const ScanMotion& motion, const SE3& T_b_l) {
  DeskewStats stats;
  if (!scan.has_time) return stats;
  stats.deskewed = true;
  const SE3 T_l_b = T_b_l.inverse();
  // p_l0 = T_l_b · T_b0_bt · T_b_l · p_lt = R·p + t with (R, t) = T_l0_lt. A firing's points share
  // one time, so the transform is cached while the time does not change.
  float cached_time = 0.0f;
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t = Eigen::Vector3f::Zero();
  bool have_cache = false;
  for (LidarPoint& p : scan.points) {
    if (!have_cache || p.time != cached_time) {
      const SE3 T_l0_lt = T_l_b * motion.T_start_t(static_cast<double>(p.time)) * T_b_l;
      R = T_l0_lt.rotation().cast<float>();
      t = T_l0_lt.translation().cast<float>();
      cached_time = p.time;
      have_cache = true;
      ++stats.motion_queries;
      stats.max_time_s = std::max(stats.max_time_s, static_cast<double>(p.time));
    }
    const Eigen::Vector3f q = R * Eigen::Vector3f(p.x, p.y, p.z) + t;
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
  }
  return stats;
}

}  // namespace lpvimo

#include "lpvimo/lidar/deskew.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>
#include <utility>

#include "lpvimo/core/error.hpp"

#include "lpvimo/core/so3.hpp"

namespace lpvimo {

SE3 ConstantTwistMotion::T_start_t(double t_s) const {
  return SE3(quat_exp(omega_b_ * t_s), v_b_ * t_s);
}

SampledMotion::SampledMotion(std::vector<double> t_s, std::vector<SE3> T_b0_bt)
    : t_s_(std::move(t_s)), T_b0_bt_(std::move(T_b0_bt)) {
  if (t_s_.size() < 2 || t_s_.size() != T_b0_bt_.size()) {
    throw InputError("SampledMotion: need at least two (time, pose) samples of equal count, got " +
                     std::to_string(t_s_.size()) + " times and " + std::to_string(T_b0_bt_.size()) +
                     " poses");
  }
  for (std::size_t i = 1; i < t_s_.size(); ++i) {
    if (!(t_s_[i] > t_s_[i - 1])) {
      throw InputError("SampledMotion: sample times must increase strictly (sample " +
                       std::to_string(i) + ")");
    }
  }
}

SE3 SampledMotion::T_start_t(double t_s) const {
  // Segment [i, i+1] containing t (the first or last one outside the samples: extrapolation).
  const auto it = std::upper_bound(t_s_.begin() + 1, t_s_.end() - 1, t_s);
  const std::size_t i = static_cast<std::size_t>(it - t_s_.begin()) - 1;
  const double tau = (t_s - t_s_[i]) / (t_s_[i + 1] - t_s_[i]);
  const SE3& a = T_b0_bt_[i];
  const SE3& b = T_b0_bt_[i + 1];
  // Rotation: a·Exp(τ·Log(a⁻¹·b)) (slerp, valid for τ outside [0, 1] too); translation linear.
  const Eigen::Quaterniond q =
      a.quaternion() * quat_exp(tau * quat_log(a.quaternion().conjugate() * b.quaternion()));
  return SE3(q, a.translation() + tau * (b.translation() - a.translation()));
}

DeskewStats deskew_scan(LidarScan& scan, const ScanMotion& motion, const SE3& T_b_l) {
  DeskewStats stats;
  if (!scan.has_time) return stats;
  stats.deskewed = true;
  const SE3 T_l_b = T_b_l.inverse();
  // p_l0 = T_l_b · T_b0_bt · T_b_l · p_lt = R·p + t with (R, t) = T_l0_lt. A firing's points share
  // one time, so the motion is queried once per distinct time: consecutive points of a firing
  // reuse the last transform, and a cloud stored beam after beam (an Ouster's rows) finds its
  // firing's transform in the table.
  struct Transform {
    Eigen::Matrix3f R;
    Eigen::Vector3f t;
  };
  std::unordered_map<float, Transform> by_time;
  const Transform* last = nullptr;
  float last_time = 0.0f;
  for (LidarPoint& p : scan.points) {
    if (!last || p.time != last_time) {
      auto [it, inserted] = by_time.try_emplace(p.time);
      if (inserted) {
        const SE3 T_l0_lt = T_l_b * motion.T_start_t(static_cast<double>(p.time)) * T_b_l;
        it->second = {T_l0_lt.rotation().cast<float>(), T_l0_lt.translation().cast<float>()};
        ++stats.motion_queries;
        stats.max_time_s = std::max(stats.max_time_s, static_cast<double>(p.time));
      }
      last = &it->second;
      last_time = p.time;
    }
    const Eigen::Vector3f q = last->R * Eigen::Vector3f(p.x, p.y, p.z) + last->t;
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
  }
  return stats;
}

}  // namespace lpvimo

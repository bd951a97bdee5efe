// How far each tracked feature lies from the epipolar line that the simulator's true camera
// motion gives it: a tracker-independent check of whether a feature is a fixed point of the
// scene (distance at the noise level) or a pattern that moves with the view.
//
// With R, t the pose of the current camera c2 in the previous one c1 (X1 = R·X2 + t), a fixed
// point seen at x1 and x2 (normalized, z = 1) satisfies x1 · (t × R·x2) = 0, i.e.
// x2 · Rᵀ(x1 × t) = 0: the epipolar line of x1 in image 2 is l = Rᵀ(x1 × t), and the distance of
// x2 from it is |l·x2| / ‖(l_x, l_y)‖ in normalized units, × f to pixels. A feature's previous
// position is xy − velocity_norm·dt (the tracker's output).
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/io/dataset.hpp"

namespace lpvimo_track {

/// T_w_b at `t_ns` interpolated in the ground truth (translation linear, rotation slerp);
/// nothing outside its span.
inline std::optional<lpvimo::SE3> true_body_pose(const std::vector<lpvimo::GroundTruthSample>& gt,
                                                 lpvimo::TimeNs t_ns) {
  if (gt.size() < 2 || t_ns < gt.front().state.t_ns || t_ns > gt.back().state.t_ns) {
    return std::nullopt;
  }
  const auto hi = std::lower_bound(
      gt.begin(), gt.end(), t_ns,
      [](const lpvimo::GroundTruthSample& s, lpvimo::TimeNs t) { return s.state.t_ns < t; });
  if (hi == gt.begin()) return hi->state.T_w_b();
  const auto lo = hi - 1;
  const double a = static_cast<double>(t_ns - lo->state.t_ns) /
                   static_cast<double>(hi->state.t_ns - lo->state.t_ns);
  return lpvimo::SE3(lo->state.q_w_b.slerp(a, hi->state.q_w_b),
                     (1 - a) * lo->state.p_w_b + a * hi->state.p_w_b);
}

/// Distance [normalized units] of x2 from the epipolar line of x1 for the motion T_c1_c2;
/// nothing when the baseline is too short for the line to be defined.
inline std::optional<double> epipolar_distance(const lpvimo::SE3& T_c1_c2,
                                               const Eigen::Vector2d& x1,
                                               const Eigen::Vector2d& x2) {
  const Eigen::Vector3d t = T_c1_c2.translation();
  if (t.norm() < 1e-4) return std::nullopt;
  const Eigen::Vector3d l = T_c1_c2.rotation().transpose() * x1.homogeneous().cross(t);
  const double n = std::hypot(l.x(), l.y());
  if (n < 1e-12) return std::nullopt;
  return std::abs(l.dot(x2.homogeneous())) / n;
}

}  // namespace lpvimo_track

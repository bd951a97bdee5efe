// Synthetic trajectories shared by the eval tests.
#pragma once

#include <Eigen/Geometry>
#include <random>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo::test {

/// n poses 1 m apart along x at 10 Hz, each rotated by a small, varying yaw.
inline PoseTrajectory straight_line(std::size_t n, double spacing_m = 1.0) {
  PoseTrajectory t;
  t.name = "line";
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i);
    t.push_back(static_cast<TimeNs>(i) * 100'000'000,
                SE3(rotation_from_rpy(0.0, 0.0, 0.01 * s), Eigen::Vector3d(spacing_m * s, 0, 0)));
  }
  return t;
}

/// A seeded random 3-D wander: positions spread over tens of metres, arbitrary orientations.
inline PoseTrajectory random_walk(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  PoseTrajectory t;
  t.name = "walk";
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i < n; ++i) {
    p += Eigen::Vector3d(normal(rng) * 3.0, normal(rng) * 2.0, normal(rng));
    R = R * so3_exp(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.2);
    t.push_back(static_cast<TimeNs>(i) * 50'000'000, SE3(R, p));
  }
  return t;
}

/// The trajectory left-multiplied by [s·R | t] (positions scaled by s first).
inline PoseTrajectory transformed(const PoseTrajectory& in, const Eigen::Matrix3d& R,
                                  const Eigen::Vector3d& t, double s = 1.0) {
  PoseTrajectory out = in;
  for (Eigen::Matrix4d& T : out.T_w_b) {
    T.block<3, 3>(0, 0) = R * T.block<3, 3>(0, 0);
    T.block<3, 1>(0, 3) = s * R * T.block<3, 1>(0, 3) + t;
  }
  return out;
}

}  // namespace lpvimo::test

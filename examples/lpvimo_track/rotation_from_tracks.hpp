// The rotation a frame's tracks imply when the translation is the true one, for lpvimo_track's
// check of whether the tracks carry a rotation error that a VIO would read as a gyro bias.
//
// Tracks x1 (previous frame) ↔ x2 (current), undistorted normalized (z = 1), the true motion
// X1 = R·X2 + t. With a rotation error δ (R' = Exp(δ)·R, δ in the previous camera's frame) a
// fixed point satisfies x̃1ᵀ·[t̂]×·Exp(δ)·R·x̃2 = 0 (t̂ = t/‖t‖). Linearized at δ = 0:
//   rᵢ(δ) = x̃1ᵀ[t̂]×R x̃2 + Jᵢ·δ,  Jᵢ = −(x̃1ᵀ[t̂]×)·[R x̃2]×,
// each scaled by 1/‖l_xy‖ of the epipolar line l = [t̂]×R x̃2 in the previous image (so that
// rᵢ is x1's distance from it, normalized units), and δ = −(ΣJᵢᵀJᵢ)⁻¹ΣJᵢᵀrᵢ, re-solved twice
// over the tracks within `trim` of the previous fit. A diagnostic, not an estimator.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo_track {

/// δ [rad] (previous camera frame) such that Exp(δ)·R fits the tracks best with the true t;
/// nothing when fewer than 8 tracks remain or the system is singular.
inline std::optional<Eigen::Vector3d> rotation_error_from_tracks(
    const lpvimo::SE3& T_c1_c2, const std::vector<Eigen::Vector2d>& x1,
    const std::vector<Eigen::Vector2d>& x2, double trim) {
  const Eigen::Vector3d t = T_c1_c2.translation();
  if (!(t.norm() > 0.0)) return std::nullopt;
  const Eigen::Vector3d t_hat = t.normalized();
  const Eigen::Matrix3d R = T_c1_c2.rotation();
  const Eigen::Matrix3d T_x = lpvimo::skew(t_hat);
  std::vector<Eigen::RowVector3d> J(x1.size());
  std::vector<double> r0(x1.size());
  for (std::size_t i = 0; i < x1.size(); ++i) {
    const Eigen::Vector3d a(x1[i].x(), x1[i].y(), 1.0),
        b = R * Eigen::Vector3d(x2[i].x(), x2[i].y(), 1.0);
    const Eigen::RowVector3d aT_tx = a.transpose() * T_x;
    // Scaled to the distance of x1 from the epipolar line l = [t̂]×R x̃2 (scale held at δ = 0).
    const Eigen::Vector3d l = T_x * b;
    const double w = 1.0 / std::max(l.head<2>().norm(), 1e-12);
    r0[i] = w * aT_tx.dot(b);
    J[i] = -w * aT_tx * lpvimo::skew(b);
  }
  std::optional<Eigen::Vector3d> delta;
  std::vector<char> use(x1.size(), 1);
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t i = 0; i < x1.size(); ++i) {
      if (!use[i]) continue;
      H += J[i].transpose() * J[i];
      g += J[i].transpose() * r0[i];
      ++n;
    }
    if (n < 8) return std::nullopt;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12)) return std::nullopt;
    delta = -ldlt.solve(g);
    for (std::size_t i = 0; i < x1.size(); ++i) {
      use[i] = std::abs(r0[i] + J[i] * *delta) <= trim;
    }
  }
  return delta;
}

}  // namespace lpvimo_track

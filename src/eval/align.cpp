// Trajectory alignment (see align.hpp).
#include "lpvimo/eval/align.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {

AlignMode parse_align_mode(std::string_view name) {
  if (name == "none") return AlignMode::kNone;
  if (name == "se3") return AlignMode::kSe3;
  if (name == "sim3") return AlignMode::kSim3;
  if (name == "origin") return AlignMode::kOrigin;
  if (name == "posyaw") return AlignMode::kPosYaw;
  throw ConfigError("unknown alignment '" + std::string(name) +
                    "' (expected se3, sim3, origin, posyaw or none)");
}

std::string to_string(AlignMode mode) {
  switch (mode) {
    case AlignMode::kNone:
      return "none";
    case AlignMode::kSe3:
      return "se3";
    case AlignMode::kSim3:
      return "sim3";
    case AlignMode::kOrigin:
      return "origin";
    case AlignMode::kPosYaw:
      return "posyaw";
  }
  return "unknown";
}

Eigen::Matrix3Xd positions_of(const PoseTrajectory& trajectory) {
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(trajectory.size()));
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    p.col(static_cast<Eigen::Index>(i)) = trajectory.position(i);
  }
  return p;
}

Alignment umeyama(const Eigen::Matrix3Xd& est, const Eigen::Matrix3Xd& ref, bool with_scale) {
  // Umeyama (1991), eqs. 34–43, with x = est and y = ref:
  //   μx, μy the means, σx² = 1/n Σ‖x_i − μx‖², Σxy = 1/n Σ (y_i − μy)(x_i − μx)ᵀ = U·D·Vᵀ,
  //   S = diag(1, 1, det(U)·det(V)), R = U·S·Vᵀ, c = tr(D·S)/σx², t = μy − c·R·μx.
  if (est.cols() != ref.cols() || est.cols() == 0) {
    throw InputError("umeyama: need equally many points, got " + std::to_string(est.cols()) +
                     " and " + std::to_string(ref.cols()));
  }
  const double n = static_cast<double>(est.cols());
  const Eigen::Vector3d mean_x = est.rowwise().mean();
  const Eigen::Vector3d mean_y = ref.rowwise().mean();
  const Eigen::Matrix3Xd x = est.colwise() - mean_x;
  const Eigen::Matrix3Xd y = ref.colwise() - mean_y;
  const double sigma_x = x.squaredNorm() / n;
  const Eigen::Matrix3d cov = y * x.transpose() / n;

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  const int rank = (d.array() > std::numeric_limits<double>::epsilon()).count();
  if (rank < 2) {
    throw InputError("umeyama: the " + std::to_string(est.cols()) +
                     " positions are degenerate (all equal or collinear); cannot align");
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;

  Alignment a;
  a.R = svd.matrixU() * S * svd.matrixV().transpose();
  a.scale = with_scale ? (d.asDiagonal() * S).trace() / sigma_x : 1.0;
  a.t = mean_y - a.scale * a.R * mean_x;
  return a;
}

Alignment align_position_yaw(const Eigen::Matrix3Xd& est, const Eigen::Matrix3Xd& ref) {
  // With centred points x̃ (est) and ỹ (ref), Σ‖ỹ − Rz(ψ)·x̃‖² is minimal where Σ ỹᵀ·Rz(ψ)·x̃ =
  // A·cos ψ + B·sin ψ is maximal, A = Σ (x̃_x·ỹ_x + x̃_y·ỹ_y), B = Σ (x̃_x·ỹ_y − x̃_y·ỹ_x); so
  // ψ = atan2(B, A) (z is untouched by Rz) and t = μy − Rz(ψ)·μx.
  if (est.cols() != ref.cols() || est.cols() == 0) {
    throw InputError("posyaw alignment: need equally many points, got " +
                     std::to_string(est.cols()) + " and " + std::to_string(ref.cols()));
  }
  const Eigen::Vector3d mean_x = est.rowwise().mean();
  const Eigen::Vector3d mean_y = ref.rowwise().mean();
  const Eigen::Matrix3Xd x = est.colwise() - mean_x;
  const Eigen::Matrix3Xd y = ref.colwise() - mean_y;
  const double A =
      (x.row(0).array() * y.row(0).array() + x.row(1).array() * y.row(1).array()).sum();
  const double B =
      (x.row(0).array() * y.row(1).array() - x.row(1).array() * y.row(0).array()).sum();
  if (A == 0.0 && B == 0.0) {
    throw InputError(
        "posyaw alignment: the positions have no horizontal extent; yaw is unobservable");
  }
  Alignment a;
  a.R = Eigen::AngleAxisd(std::atan2(B, A), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  a.t = mean_y - a.R * mean_x;
  return a;
}

Alignment align(const PoseTrajectory& ref, const PoseTrajectory& est, AlignMode mode) {
  if (ref.size() != est.size() || ref.empty()) {
    throw InputError("align: '" + est.name + "' (" + std::to_string(est.size()) + " poses) and '" +
                     ref.name + "' (" + std::to_string(ref.size()) +
                     " poses) must be matched pose by pose first");
  }
  switch (mode) {
    case AlignMode::kNone:
      return {};
    case AlignMode::kSe3:
      return umeyama(positions_of(est), positions_of(ref), false);
    case AlignMode::kSim3:
      return umeyama(positions_of(est), positions_of(ref), true);
    case AlignMode::kPosYaw:
      return align_position_yaw(positions_of(est), positions_of(ref));
    case AlignMode::kOrigin: {
      // evo's align_origin: T = Q_0 · P_0⁻¹, applied on the left of every estimate pose.
      const Eigen::Matrix4d T = ref.T_w_b.front() * transpose_inverse(est.T_w_b.front());
      Alignment a;
      a.R = T.block<3, 3>(0, 0);
      a.t = T.block<3, 1>(0, 3);
      return a;
    }
  }
  return {};
}

AlignmentAngles alignment_angles(const Alignment& alignment) {
  // R = Swing·Rz(ψ): the twist of q about z is (q_w, 0, 0, q_z) normalised, ψ = 2·atan2(q_z, q_w);
  // the twist leaves ẑ in place, so R·ẑ = Swing·ẑ and the tilt is its angle to ẑ.
  const Eigen::Quaterniond q(alignment.R);
  AlignmentAngles a;
  a.tilt_rad = std::acos(std::clamp(alignment.R(2, 2), -1.0, 1.0));
  a.yaw_rad = wrap_angle(2.0 * std::atan2(q.z(), q.w()));
  return a;
}

PoseTrajectory apply_alignment(const Alignment& alignment, const PoseTrajectory& est) {
  // As evo: scale the positions first, then left-multiply [R, t].
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.block<3, 3>(0, 0) = alignment.R;
  M.block<3, 1>(0, 3) = alignment.t;
  PoseTrajectory out = est;
  for (Eigen::Matrix4d& T : out.T_w_b) {
    T.block<3, 1>(0, 3) *= alignment.scale;
    T = (M * T).eval();
  }
  return out;
}

}  // namespace lpvimo

// Alignment of an estimate to a reference before computing errors: Umeyama SE(3)/Sim(3) on the
// positions (as evo), first-pose alignment (as the paper's Table 1), yaw + translation (4-DoF,
// the observable part for visual-inertial odometry) or none.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo {

/// How the estimate is mapped onto the reference.
enum class AlignMode { kNone, kSe3, kSim3, kOrigin, kPosYaw };

/// "none", "se3", "sim3", "origin", "posyaw" → mode; anything else is a ConfigError.
AlignMode parse_align_mode(std::string_view name);
std::string to_string(AlignMode mode);

/// The map x ↦ scale·R·x + t applied to estimate positions; poses become [R·R_i, scale·R·p_i + t].
/// R is a rotation except for kOrigin on non-orthonormal input, where it is Q_0·P_0⁻¹ exactly.
struct Alignment {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  ///< [m]
  double scale = 1.0;
};

/// Least-squares Sim(3)/SE(3) (Umeyama, PAMI 1991) taking the points `est` (3×n) onto `ref`:
/// minimises Σ‖ref_i − (s·R·est_i + t)‖². InputError when the cross-covariance has rank < 2.
Alignment umeyama(const Eigen::Matrix3Xd& est, const Eigen::Matrix3Xd& ref, bool with_scale);

/// Yaw-only rotation about z plus a translation minimising Σ‖ref_i − (Rz(ψ)·est_i + t)‖².
Alignment align_position_yaw(const Eigen::Matrix3Xd& est, const Eigen::Matrix3Xd& ref);

/// The alignment of `est` onto `ref` (matched pose by pose, equal sizes) for the given mode.
/// kOrigin maps the first estimate pose exactly onto the first reference pose.
Alignment align(const PoseTrajectory& ref, const PoseTrajectory& est, AlignMode mode);

/// The alignment's rotation split into a twist about the vertical z (yaw, first) and a swing
/// about a horizontal axis (tilt: the angle between R·ẑ and ẑ): with a gravity-aligned
/// reference, the tilt of a first-pose alignment is the estimate's initial attitude error.
struct AlignmentAngles {
  double tilt_rad = 0.0;  ///< [0, π]
  double yaw_rad = 0.0;   ///< (−π, π]
};
AlignmentAngles alignment_angles(const Alignment& alignment);

/// The estimate with the alignment applied to every pose.
PoseTrajectory apply_alignment(const Alignment& alignment, const PoseTrajectory& est);

/// Positions of a trajectory as a 3×n matrix [m].
Eigen::Matrix3Xd positions_of(const PoseTrajectory& trajectory);

}  // namespace lpvimo

// A timestamped sequence of poses T_w_b as read from a trajectory file (or produced by a runner).
// The poses are kept as raw 4×4 matrices: KITTI files print rotations with 9 decimals that are
// not exactly orthonormal, and agreeing with evo to 1e-9 requires using them exactly as given.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/time.hpp"

namespace lpvimo {

/// Poses T_w_b with optional stamps; `t_ns` is either empty (KITTI without a times file:
/// association by index) or holds one strictly increasing stamp per pose.
struct PoseTrajectory {
  std::string name;                    ///< label for messages, legends and stats (e.g. file name)
  std::vector<TimeNs> t_ns;            ///< stamps [ns]; empty when the source has none
  std::vector<Eigen::Matrix4d> T_w_b;  ///< raw homogeneous poses, rotation block as given

  std::size_t size() const { return T_w_b.size(); }
  bool empty() const { return T_w_b.empty(); }
  bool has_stamps() const { return !t_ns.empty(); }

  /// Position p_w_b of pose i [m].
  Eigen::Vector3d position(std::size_t i) const { return T_w_b[i].block<3, 1>(0, 3); }
  /// Rotation block of pose i, exactly as stored (not re-orthonormalized).
  Eigen::Matrix3d rotation(std::size_t i) const { return T_w_b[i].block<3, 3>(0, 0); }

  /// Appends a stamped pose (for runners writing their estimate).
  void push_back(TimeNs stamp_ns, const SE3& pose) {
    t_ns.push_back(stamp_ns);
    T_w_b.push_back(pose.matrix());
  }

  /// The sub-trajectory of the given indices (stamps follow when present).
  PoseTrajectory subset(const std::vector<std::size_t>& indices) const;

  /// Seconds of each pose after the first one (stamped), or the pose index (no stamps).
  std::vector<double> time_axis() const;

  /// Sum of the distances between consecutive positions [m].
  double path_length_m() const;
};

/// Pose inverse as evo computes it, [Rᵀ, −Rᵀ·t]: for a rotation block that is not exactly
/// orthonormal (KITTI files) this is the transpose, not the true inverse, and using it wherever
/// evo inverts a pose is what makes the errors agree with evo to 1e-9.
Eigen::Matrix4d transpose_inverse(const Eigen::Matrix4d& T);

}  // namespace lpvimo

// PoseTrajectory helpers.
#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo {

PoseTrajectory PoseTrajectory::subset(const std::vector<std::size_t>& indices) const {
  PoseTrajectory out;
  out.name = name;
  out.T_w_b.reserve(indices.size());
  for (const std::size_t i : indices) {
    out.T_w_b.push_back(T_w_b.at(i));
    if (has_stamps()) out.t_ns.push_back(t_ns.at(i));
  }
  return out;
}

std::vector<double> PoseTrajectory::time_axis() const {
  std::vector<double> axis(size());
  for (std::size_t i = 0; i < size(); ++i) {
    // Differences of int64 ns first: an epoch stamp as a double would lose sub-µs digits.
    axis[i] = has_stamps() ? ns_to_s(t_ns[i] - t_ns[0]) : static_cast<double>(i);
  }
  return axis;
}

double PoseTrajectory::path_length_m() const {
  double length = 0.0;
  for (std::size_t i = 1; i < size(); ++i) length += (position(i) - position(i - 1)).norm();
  return length;
}

Eigen::Matrix4d transpose_inverse(const Eigen::Matrix4d& T) {
  Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d Rt = T.block<3, 3>(0, 0).transpose();
  inv.block<3, 3>(0, 0) = Rt;
  inv.block<3, 1>(0, 3) = -Rt * T.block<3, 1>(0, 3);
  return inv;
}

}  // namespace lpvimo

// Writers of TUM, KITTI and EuRoC/ASL trajectory files (see trajectory_io.hpp).
#include <Eigen/Geometry>
#include <charconv>
#include <fstream>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/trajectory_io.hpp"

namespace lpvimo {
namespace {

/// Shortest text that reads back to the same double.
std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

/// Unit quaternion of a (possibly slightly non-orthonormal) rotation block.
Eigen::Quaterniond quaternion_of(const Eigen::Matrix4d& T) {
  return Eigen::Quaterniond(Eigen::Matrix3d(T.block<3, 3>(0, 0))).normalized();
}

}  // namespace

void write_trajectory(const std::string& path, const PoseTrajectory& trajectory,
                      TrajectoryFormat format) {
  if (format == TrajectoryFormat::kAuto) {
    throw ConfigError(path + ": choose a trajectory format to write (tum, kitti or asl)");
  }
  if (format != TrajectoryFormat::kKitti && trajectory.t_ns.size() != trajectory.size()) {
    throw InputError(path + ": " + to_string(format) + " needs one stamp per pose, '" +
                     trajectory.name + "' has " + std::to_string(trajectory.t_ns.size()) +
                     " stamps for " + std::to_string(trajectory.size()) + " poses");
  }
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open for writing");
  if (format == TrajectoryFormat::kAsl)
    out << "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z\n";
  if (format == TrajectoryFormat::kTum) out << "# t[s] tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Eigen::Matrix4d& T = trajectory.T_w_b[i];
    if (format == TrajectoryFormat::kKitti) {
      for (int k = 0; k < 12; ++k) out << (k ? " " : "") << shortest(T(k / 4, k % 4));
      out << '\n';
      continue;
    }
    const Eigen::Quaterniond q = quaternion_of(T);
    const std::string p = shortest(T(0, 3)) + (format == TrajectoryFormat::kAsl ? "," : " ") +
                          shortest(T(1, 3)) + (format == TrajectoryFormat::kAsl ? "," : " ") +
                          shortest(T(2, 3));
    if (format == TrajectoryFormat::kTum) {
      out << format_ns_as_seconds(trajectory.t_ns[i]) << ' ' << p << ' ' << shortest(q.x()) << ' '
          << shortest(q.y()) << ' ' << shortest(q.z()) << ' ' << shortest(q.w()) << '\n';
    } else {
      out << trajectory.t_ns[i] << ',' << p << ',' << shortest(q.w()) << ',' << shortest(q.x())
          << ',' << shortest(q.y()) << ',' << shortest(q.z()) << '\n';
    }
  }
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace lpvimo

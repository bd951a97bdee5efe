// Readers of TUM, KITTI and EuRoC/ASL trajectory files (see trajectory_io.hpp).
#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/csv_table.hpp"
#include "lpvimo/io/trajectory_io.hpp"

namespace lpvimo {
namespace {

/// One data line: its 1-based number in the file and its fields.
struct DataLine {
  std::size_t number = 0;
  std::vector<std::string_view> fields;
};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

bool is_data_line(std::string_view line) {
  const std::string_view t = trim(line);
  return !t.empty() && t.front() != '#';
}

/// Splits on commas (each field trimmed) or on runs of blanks.
std::vector<std::string_view> split_fields(std::string_view line, bool commas) {
  std::vector<std::string_view> fields;
  if (commas) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(trim(line.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (!fields.empty() && fields.back().empty()) fields.pop_back();  // trailing comma
    return fields;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

std::string where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

/// Finite double from a field (parse_finite_decimal: locale-free and correctly rounded, like
/// numpy).
double to_double(std::string_view field, const std::string& path, std::size_t line) {
  const std::optional<double> value = parse_finite_decimal(field);
  if (!value) {
    throw InputError(where(path, line) + "'" + std::string(field) + "' is not a finite number");
  }
  return *value;
}

TimeNs to_stamp_ns(std::string_view field, int scale_pow10, const std::string& path,
                   std::size_t line) {
  const auto value = parse_scaled_decimal(field, scale_pow10);
  if (!value) {
    throw InputError(where(path, line) + "'" + std::string(field) + "' is not a valid time stamp");
  }
  return *value;
}

/// Whether a decimal accepted by parse_scaled_decimal has a non-zero fraction: "0.5", "15e-1",
/// "1e-20" do; "2", "2.000", "1.5e3", "25000e-1" do not.
bool has_fraction(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::string digits;  // of the mantissa, without the point
  long shift = 0;      // value = digits · 10^shift
  bool seen_point = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isdigit(static_cast<unsigned char>(c))) {
      digits.push_back(c);
      if (seen_point) --shift;
    } else if (c == '.') {
      seen_point = true;
    } else {
      break;
    }
  }
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    const bool negative = i < text.size() && text[i] == '-';
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    long exponent = 0;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
      if (exponent < 100000) exponent = exponent * 10 + (text[i] - '0');
    }
    shift += negative ? -exponent : exponent;
  }
  while (!digits.empty() && digits.back() == '0') {
    digits.pop_back();
    ++shift;
  }
  return !digits.empty() && shift < 0;
}

/// Removes a UTF-8 byte order mark from the start of the first line.
void strip_bom(std::string& line) {
  if (line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
}

std::ifstream open_or_throw(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open trajectory file");
  return in;
}

/// All data lines of a file, split; `storage` keeps the text the views point into.
std::vector<DataLine> read_data_lines(const std::string& path, bool commas,
                                      std::vector<std::string>& storage) {
  std::ifstream in = open_or_throw(path);
  std::vector<std::size_t> numbers;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (number == 1) strip_bom(line);
    if (!is_data_line(line)) continue;
    storage.push_back(line);
    numbers.push_back(number);
  }
  std::vector<DataLine> lines(storage.size());
  for (std::size_t k = 0; k < storage.size(); ++k) {
    lines[k].number = numbers[k];
    lines[k].fields = split_fields(storage[k], commas);
  }
  return lines;
}

// An ASL file's header, where its names say so, must give the quaternion as w, x, y, z.
void check_asl_header(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  std::string line;
  if (!std::getline(in, line)) return;
  strip_bom(line);
  if (line.empty() || line[0] != '#') return;
  std::vector<std::string> names;
  for (const std::string_view f : split_fields(std::string_view(line).substr(1), true)) {
    names.emplace_back(f);
  }
  require_wxyz_quaternion_columns(names, 4, path);
}

void require_fields(const DataLine& l, std::size_t expected, bool at_least, const char* format,
                    const std::string& path) {
  const bool ok = at_least ? l.fields.size() >= expected : l.fields.size() == expected;
  if (!ok) {
    throw InputError(where(path, l.number) + format + " line needs " +
                     (at_least ? "at least " : "") + std::to_string(expected) + " fields, found " +
                     std::to_string(l.fields.size()));
  }
}

/// Pose from a position and a quaternion (w, x, y, z); the quaternion is normalized first, of
/// any norm, as evo does (its transformations.quaternion_matrix), so both read a file alike.
/// A position beyond 10⁹ m (past the Moon) is a corrupt value: its squares overflow the
/// alignment and the statistics, which then printed inf and nan.
void check_position(const Eigen::Vector3d& p, const std::string& path, std::size_t line) {
  if (!(p.cwiseAbs().maxCoeff() <= 1e9)) {
    throw InputError(where(path, line) + "position beyond 1e9 m");
  }
}

Eigen::Matrix4d pose_from_quaternion(const Eigen::Vector3d& p, double qw, double qx, double qy,
                                     double qz, const std::string& path, std::size_t line) {
  check_position(p, path, line);
  Eigen::Quaterniond q(qw, qx, qy, qz);
  if (!(q.norm() > 1e-12)) throw InputError(where(path, line) + "zero-norm quaternion");
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 3>(0, 0) = q.normalized().toRotationMatrix();
  T.block<3, 1>(0, 3) = p;
  return T;
}

void check_increasing(const PoseTrajectory& traj, const std::vector<std::size_t>& line_numbers,
                      const std::string& path) {
  for (std::size_t i = 1; i < traj.t_ns.size(); ++i) {
    if (traj.t_ns[i] <= traj.t_ns[i - 1]) {
      throw InputError(where(path, line_numbers[i]) + "stamp " +
                       format_ns_as_seconds(traj.t_ns[i]) + " s is not after the previous one (" +
                       format_ns_as_seconds(traj.t_ns[i - 1]) + " s, line " +
                       std::to_string(line_numbers[i - 1]) + ")");
    }
  }
}

std::vector<TimeNs> read_times_file(const std::string& path, std::vector<std::size_t>& numbers) {
  std::vector<std::string> storage;
  std::vector<TimeNs> stamps;
  for (const DataLine& l : read_data_lines(path, false, storage)) {
    require_fields(l, 1, false, "times", path);
    stamps.push_back(to_stamp_ns(l.fields[0], 9, path, l.number));
    numbers.push_back(l.number);
  }
  return stamps;
}

}  // namespace

TrajectoryFormat detect_trajectory_format(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (number == 1) strip_bom(line);
    if (!is_data_line(line)) continue;
    if (line.find(',') != std::string::npos) return TrajectoryFormat::kAsl;
    const std::size_t n = split_fields(line, false).size();
    if (n == 12) return TrajectoryFormat::kKitti;
    if (n == 8) return TrajectoryFormat::kTum;
    throw InputError(where(path, number) + "cannot detect the trajectory format from " +
                     std::to_string(n) +
                     " fields (KITTI has 12, TUM 8, ASL is comma-separated); force it");
  }
  throw InputError(path + ": no data lines, cannot detect the trajectory format");
}

PoseTrajectory read_trajectory(const std::string& path, TrajectoryFormat format,
                               const std::string& kitti_times_path) {
  if (format == TrajectoryFormat::kAuto) format = detect_trajectory_format(path);
  if (!kitti_times_path.empty() && format != TrajectoryFormat::kKitti) {
    throw InputError(path + ": a times file only applies to KITTI trajectories, this is " +
                     to_string(format));
  }
  PoseTrajectory traj;
  traj.name = path;
  if (format == TrajectoryFormat::kAsl) check_asl_header(path);
  std::vector<std::string> storage;
  const std::vector<DataLine> lines =
      read_data_lines(path, format == TrajectoryFormat::kAsl, storage);
  if (lines.empty()) throw InputError(path + ": no poses in trajectory file");
  std::vector<std::size_t> line_numbers;
  for (const DataLine& l : lines) {
    const auto num = [&](std::size_t k) { return to_double(l.fields[k], path, l.number); };
    line_numbers.push_back(l.number);
    switch (format) {
      case TrajectoryFormat::kKitti: {
        require_fields(l, 12, false, "KITTI", path);
        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 4; ++c) T(r, c) = num(static_cast<std::size_t>(4 * r + c));
        }
        check_position(T.block<3, 1>(0, 3), path, l.number);
        traj.T_w_b.push_back(T);
        break;
      }
      case TrajectoryFormat::kTum:
        require_fields(l, 8, false, "TUM", path);
        traj.t_ns.push_back(to_stamp_ns(l.fields[0], 9, path, l.number));
        traj.T_w_b.push_back(pose_from_quaternion({num(1), num(2), num(3)}, num(7), num(4), num(5),
                                                  num(6), path, l.number));
        break;
      case TrajectoryFormat::kAsl:
        require_fields(l, 8, true, "ASL", path);
        traj.t_ns.push_back(to_stamp_ns(l.fields[0], 0, path, l.number));
        if (has_fraction(l.fields[0])) {
          throw InputError(where(path, l.number) + "ASL stamp '" + std::string(l.fields[0]) +
                           "' has a fraction: ASL stamps are integer nanoseconds; this looks "
                           "like seconds (TUM is 't x y z qx qy qz qw', blank-separated)");
        }
        traj.T_w_b.push_back(pose_from_quaternion({num(1), num(2), num(3)}, num(4), num(5), num(6),
                                                  num(7), path, l.number));
        break;
      case TrajectoryFormat::kAuto:
        break;
    }
  }
  if (!kitti_times_path.empty()) {
    std::vector<std::size_t> time_lines;
    traj.t_ns = read_times_file(kitti_times_path, time_lines);
    if (traj.t_ns.size() != traj.T_w_b.size()) {
      throw InputError(kitti_times_path + ": " + std::to_string(traj.t_ns.size()) +
                       " stamps for the " + std::to_string(traj.T_w_b.size()) + " poses of " +
                       path);
    }
    check_increasing(traj, time_lines, kitti_times_path);
  } else {
    check_increasing(traj, line_numbers, path);
  }
  return traj;
}

}  // namespace lpvimo

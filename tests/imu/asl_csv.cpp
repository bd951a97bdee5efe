#include "asl_csv.hpp"

#include <fstream>
#include <sstream>

#include "lpvimo/core/error.hpp"

namespace lpvimo::test {
namespace {

// Rows of numbers; the first column as int64 (ns stamps exceed a double's 53 bits).
template <typename RowFn>
void for_each_row(const std::string& path, size_t min_cols, RowFn fn) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');
    TimeNs t = 0;
    std::vector<double> v;
    try {
      t = std::stoll(cell);
      while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    } catch (const std::exception&) {
      throw InputError(path + ":" + std::to_string(line_no) + ": not a number in '" + line + "'");
    }
    if (v.size() + 1 < min_cols) {
      throw InputError(path + ":" + std::to_string(line_no) + ": expected " +
                       std::to_string(min_cols) + " columns");
    }
    fn(t, v);
  }
}

}  // namespace

std::vector<ImuSample> read_asl_imu(const std::string& path) {
  std::vector<ImuSample> out;
  for_each_row(path, 7, [&](TimeNs t, const std::vector<double>& v) {
    ImuSample s;
    s.t_ns = t;
    s.gyro_radps = Eigen::Vector3d(v[0], v[1], v[2]);
    s.acc_mps2 = Eigen::Vector3d(v[3], v[4], v[5]);
    out.push_back(s);
  });
  return out;
}

std::vector<NavState> read_asl_groundtruth(const std::string& path, bool* has_vb) {
  std::vector<NavState> out;
  bool all = true;
  for_each_row(path, 8, [&](TimeNs t, const std::vector<double>& v) {
    NavState s;
    s.t_ns = t;
    s.p_w_b = Eigen::Vector3d(v[0], v[1], v[2]);
    s.q_w_b = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();
    if (v.size() >= 16) {
      s.v_w = Eigen::Vector3d(v[7], v[8], v[9]);
      s.b_g = Eigen::Vector3d(v[10], v[11], v[12]);
      s.b_a = Eigen::Vector3d(v[13], v[14], v[15]);
    } else {
      all = false;
    }
    out.push_back(s);
  });
  if (has_vb) *has_vb = all && !out.empty();
  return out;
}

ConfigReader read_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.rfind("%YAML:", 0) == 0) text = text.substr(text.find('\n') + 1);
  return ConfigReader::from_string(text, path);
}

}  // namespace lpvimo::test

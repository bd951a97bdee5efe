#include "lpvimo/imu/static_init.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "config_check.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {
std::string check_line(const char* what, double value, const char* op, double limit, bool ok) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%s = %.4g (%s %.4g): %s\n", what, value, op, limit,
                ok ? "ok" : "FAIL");
  return buf;
}
}  // namespace

StaticInitParams StaticInitParams::load(const ConfigReader& cfg) {
  StaticInitParams p;
  using imu_detail::get_checked;
  get_checked(cfg, "gravity_mps2", p.gravity_mps2);
  get_checked(cfg, "min_duration_s", p.min_duration_s);
  get_checked(cfg, "block_s", p.block_s);
  get_checked(cfg, "max_acc_deviation_mps2", p.max_acc_deviation_mps2);
  get_checked(cfg, "max_gyro_deviation_radps", p.max_gyro_deviation_radps);
  get_checked(cfg, "max_gravity_error_mps2", p.max_gravity_error_mps2);
  return p;
}

StaticInitResult static_initialize(const std::vector<ImuSample>& window,
                                   const StaticInitParams& params) {
  if (window.size() < 2) {
    throw InputError("static_initialize: need at least 2 IMU samples, got " +
                     std::to_string(window.size()));
  }
  StaticInitResult r;
  r.n_samples = static_cast<int>(window.size());
  r.duration_s = ns_to_s(window.back().t_ns - window.front().t_ns);
  Eigen::Vector3d acc_sum = Eigen::Vector3d::Zero(), gyro_sum = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window) {
    if (!s.acc_mps2.allFinite() || !s.gyro_radps.allFinite()) {
      throw InputError("static_initialize: non-finite IMU sample at " + std::to_string(s.t_ns) +
                       " ns");
    }
    acc_sum += s.acc_mps2;
    gyro_sum += s.gyro_radps;
  }
  const double n = static_cast<double>(window.size());
  r.acc_mean_mps2 = acc_sum / n;
  r.gyro_bias = gyro_sum / n;
  Eigen::Vector3d acc_var = Eigen::Vector3d::Zero(), gyro_var = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window) {
    acc_var += (s.acc_mps2 - r.acc_mean_mps2).cwiseAbs2();
    gyro_var += (s.gyro_radps - r.gyro_bias).cwiseAbs2();
  }
  r.acc_std_mps2 = (acc_var / (n - 1.0)).cwiseSqrt();
  r.gyro_std_radps = (gyro_var / (n - 1.0)).cwiseSqrt();
  r.gyro_bias_std_error_radps = r.gyro_std_radps / std::sqrt(n);

  // Block means: consecutive blocks of block_s (the last partial block joins the previous one).
  size_t begin = 0;
  while (begin < window.size()) {
    size_t end = begin;
    while (end < window.size() && ns_to_s(window[end].t_ns - window[begin].t_ns) < params.block_s) {
      ++end;
    }
    if (window.size() - end > 0 &&
        ns_to_s(window.back().t_ns - window[end].t_ns) < params.block_s) {
      end = window.size();
    }
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), g = Eigen::Vector3d::Zero();
    for (size_t k = begin; k < end; ++k) {
      a += window[k].acc_mps2;
      g += window[k].gyro_radps;
    }
    const double m = static_cast<double>(end - begin);
    r.acc_deviation_mps2 = std::max(r.acc_deviation_mps2, (a / m - r.acc_mean_mps2).norm());
    r.gyro_deviation_radps = std::max(r.gyro_deviation_radps, (g / m - r.gyro_bias).norm());
    begin = end;
  }

  const double g_err = std::abs(r.acc_mean_mps2.norm() - params.gravity_mps2);
  const bool ok_dur = r.duration_s >= params.min_duration_s;
  const bool ok_acc = r.acc_deviation_mps2 <= params.max_acc_deviation_mps2;
  const bool ok_gyro = r.gyro_deviation_radps <= params.max_gyro_deviation_radps;
  const bool ok_g = g_err <= params.max_gravity_error_mps2;
  r.is_static = ok_dur && ok_acc && ok_gyro && ok_g;
  r.report = "static init over " + std::to_string(r.n_samples) + " samples [" +
             std::to_string(window.front().t_ns) + ", " + std::to_string(window.back().t_ns) +
             "] ns: " + (r.is_static ? "static" : "NOT static") + "\n";
  r.report += check_line("  duration_s", r.duration_s, ">=", params.min_duration_s, ok_dur);
  r.report += check_line("  acc block-mean deviation [m/s^2]", r.acc_deviation_mps2,
                         "<=", params.max_acc_deviation_mps2, ok_acc);
  r.report += check_line("  gyro block-mean deviation [rad/s]", r.gyro_deviation_radps,
                         "<=", params.max_gyro_deviation_radps, ok_gyro);
  r.report +=
      check_line("  | |mean acc| - g | [m/s^2]", g_err, "<=", params.max_gravity_error_mps2, ok_g);
  char vib[128];
  std::snprintf(vib, sizeof(vib), "  (raw std, vibration: acc %.3g m/s^2, gyro %.3g rad/s)\n",
                r.acc_std_mps2.maxCoeff(), r.gyro_std_radps.maxCoeff());
  r.report += vib;

  // At rest the specific force is −g expressed in b: up_b = mean acc / |mean acc|. The
  // orientation is the smallest rotation taking up_b to z, with its yaw then removed.
  if (r.acc_mean_mps2.norm() > 1e-9) {
    r.up_b = r.acc_mean_mps2.normalized();
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(r.up_b, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d R_yaw0 =
        Eigen::AngleAxisd(-yaw_of(R), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
    r.q_w_b = Eigen::Quaterniond(R_yaw0).normalized();
  }
  return r;
}

// Product of two Gaussians per axis: prior N(0, σ_p²) and measurement m with σ_m². The posterior
// information is the sum 1/σ² = 1/σ_p² + 1/σ_m², its mean σ²·m/σ_m² (the prior's mean is 0).
GyroBiasEstimate gyro_bias_after_window(const StaticInitResult& window, double prior_sigma_radps) {
  if (!(prior_sigma_radps > 0.0)) {
    throw InputError("gyro_bias_after_window: prior sigma must be > 0, got " +
                     std::to_string(prior_sigma_radps));
  }
  GyroBiasEstimate e;
  for (int i = 0; i < 3; ++i) {
    const double var_m =
        std::pow(window.gyro_bias_std_error_radps[i], 2) + kEarthRateRadps * kEarthRateRadps;
    const double var = 1.0 / (1.0 / (prior_sigma_radps * prior_sigma_radps) + 1.0 / var_m);
    e.mean_radps[i] = var * window.gyro_bias[i] / var_m;
    e.sigma_radps[i] = std::sqrt(var);
  }
  return e;
}

NavState StaticInitResult::initial_state(TimeNs t_ns) const {
  if (!is_static) throw InputError("static initialisation requested on a moving start:\n" + report);
  NavState s;
  s.t_ns = t_ns;
  s.q_w_b = q_w_b;
  s.b_g = gyro_bias;
  return s;
}

}  // namespace lpvimo

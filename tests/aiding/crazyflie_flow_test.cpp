// The raw angular-flow model against real Crazyflie flights (UTIL 0425-traj17/18): mocap
// velocity and attitude, the IMU gyro and the ToF range give the predicted flow; the residual
// statistics and the fitted flow scale are printed and bounded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lpvimo/aiding/flow_model.hpp"
#include "lpvimo/io/dataset_reader.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

constexpr TimeNs kMs = 1000000;

// Index of the first element with t_ns ≥ t.
template <typename V, typename F>
std::size_t lower(const V& v, TimeNs t, F stamp) {
  return static_cast<std::size_t>(
      std::partition_point(v.begin(), v.end(), [&](const auto& s) { return stamp(s) < t; }) -
      v.begin());
}

struct GtAt {
  bool ok = false;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

GtAt gt_at(const std::vector<GroundTruthSample>& gt, TimeNs t) {
  GtAt out;
  const auto stamp = [](const GroundTruthSample& s) { return s.state.t_ns; };
  const std::size_t j = lower(gt, t, stamp);
  if (j == 0 || j >= gt.size()) return out;
  const NavState &a = gt[j - 1].state, &b = gt[j].state;
  if (b.t_ns - a.t_ns > 50 * kMs) return out;  // a gap in the mocap
  const double u = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  out.ok = true;
  out.p = (1 - u) * a.p_w_b + u * b.p_w_b;
  out.q = a.q_w_b.slerp(u, b.q_w_b);
  return out;
}

struct Fit {  // least-squares slope of y on x through the origin
  double sxy = 0, sxx = 0;
  void add(double x, double y) { sxy += x * y, sxx += x * x; }
  double slope() const { return sxx > 0 ? sxy / sxx : 0.0; }
};

struct FlightStats {
  std::size_t n = 0;
  Eigen::Vector2d rms = Eigen::Vector2d::Zero(), rms_no_gyro = Eigen::Vector2d::Zero();
  Eigen::Vector2d rms_fitted = Eigen::Vector2d::Zero();
  double scale = 0.0;                 // whole-flow scale
  double trans_scale[3] = {0, 0, 0};  // translational scale per speed bin
  std::size_t bin_n[3] = {0, 0, 0};
};

FlightStats flow_model_stats(const std::string& root) {
  const DatasetReader reader(root);
  const auto& gt = reader.ground_truth();
  const auto& imu = reader.imu();
  const auto& range = reader.range();
  const FlowMount mount = FlowMount::from(reader.calib().flow->base.T_b_s, FlowViewAxis::kMinusZ);
  struct Row {
    Eigen::Vector2d z, full, no_gyro, trans, rot;
    double speed;
  };
  std::vector<Row> rows;
  for (const FlowSample& f : reader.flow()) {
    const TimeNs t = f.t_ns;
    // ToF range at t (linear between neighbours less than 100 ms apart).
    const std::size_t r = lower(range, t, [](const RangeSample& s) { return s.t_ns; });
    if (r == 0 || r >= range.size() || range[r].t_ns - range[r - 1].t_ns > 100 * kMs) continue;
    const double ur = static_cast<double>(t - range[r - 1].t_ns) /
                      static_cast<double>(range[r].t_ns - range[r - 1].t_ns);
    const double d = (1 - ur) * range[r - 1].range_m + ur * range[r].range_m;
    if (d < 0.3) continue;  // in flight only (as the calibration's checks)
    // Mocap attitude at t, velocity by central difference over ±50 ms (1 mm quantisation).
    const GtAt g0 = gt_at(gt, t), gm = gt_at(gt, t - 50 * kMs), gp = gt_at(gt, t + 50 * kMs);
    if (!g0.ok || !gm.ok || !gp.ok) continue;
    const Eigen::Vector3d v_w = (gp.p - gm.p) / 0.1;
    // Gyro averaged over the flow frame (the ~10 ms before the stamp).
    const auto imu_stamp = [](const ImuSample& s) { return s.t_ns; };
    const std::size_t i0 = lower(imu, t - 10 * kMs, imu_stamp), i1 = lower(imu, t, imu_stamp);
    if (i1 <= i0 || i1 >= imu.size()) continue;
    Eigen::Vector3d omega = Eigen::Vector3d::Zero();
    for (std::size_t i = i0; i < i1; ++i) omega += imu[i].gyro_radps;
    omega /= static_cast<double>(i1 - i0);
    const Eigen::Matrix3d R = g0.q.toRotationMatrix();
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    Row row;
    row.z = Eigen::Vector2d(f.flow_x_radps, f.flow_y_radps);
    row.full = predict_angular_flow(mount, R, v_w, omega, zero, d, 1.0).z;
    row.no_gyro = predict_angular_flow(mount, R, v_w, zero, zero, d, 1.0).z;
    // Rotational part alone (no translation): v = 0.
    row.rot = predict_angular_flow(mount, R, zero, omega, zero, d, 1.0).z;
    row.trans = row.full - row.rot;
    row.speed = v_w.head<2>().norm();
    rows.push_back(row);
  }
  FlightStats s;
  s.n = rows.size();
  if (rows.empty()) return s;
  Fit whole, bins[3];
  for (const Row& r : rows) {
    for (int a = 0; a < 2; ++a) {
      s.rms[a] += std::pow(r.z[a] - r.full[a], 2);
      s.rms_no_gyro[a] += std::pow(r.z[a] - r.no_gyro[a], 2);
      whole.add(r.full[a], r.z[a]);
      const int b = r.speed < 0.3 ? 0 : (r.speed < 0.6 ? 1 : 2);
      bins[b].add(r.trans[a], r.z[a] - r.rot[a]);
    }
    ++s.bin_n[r.speed < 0.3 ? 0 : (r.speed < 0.6 ? 1 : 2)];
  }
  s.scale = whole.slope();
  for (const Row& r : rows) {
    for (int a = 0; a < 2; ++a) s.rms_fitted[a] += std::pow(r.z[a] - s.scale * r.full[a], 2);
  }
  const double n = static_cast<double>(rows.size());
  s.rms = (s.rms / n).cwiseSqrt();
  s.rms_no_gyro = (s.rms_no_gyro / n).cwiseSqrt();
  s.rms_fitted = (s.rms_fitted / n).cwiseSqrt();
  for (int b = 0; b < 3; ++b) s.trans_scale[b] = bins[b].slope();
  return s;
}

// `calib_rms` is the flight's own check (calib.yaml residual_rms_vs_mocap_model_rad_s), computed
// by the data conversion independently of this code.
void check_flight(const std::string& root, const char* name, const Eigen::Vector2d& calib_rms) {
  const FlightStats s = flow_model_stats(root);
  std::printf("%s: n %zu, rms x/y %.3f/%.3f rad/s (no gyro %.3f/%.3f, fitted scale %.3f/%.3f), "
              "flow scale %.3f; translational scale by speed <0.3/0.3-0.6/>0.6 m/s: %.3f (%zu) "
              "%.3f (%zu) %.3f (%zu)\n",
              name, s.n, s.rms.x(), s.rms.y(), s.rms_no_gyro.x(), s.rms_no_gyro.y(),
              s.rms_fitted.x(), s.rms_fitted.y(), s.scale, s.trans_scale[0], s.bin_n[0],
              s.trans_scale[1], s.bin_n[1], s.trans_scale[2], s.bin_n[2]);
  EXPECT_GT(s.n, 2500u);
  // Same model, same data: the residual agrees with the conversion's check (quantisation
  // 0.2 rad/s plus the dropped frames dominate it).
  EXPECT_NEAR(s.rms.x(), calib_rms.x(), 0.01);
  EXPECT_NEAR(s.rms.y(), calib_rms.y(), 0.01);
  // The rotation compensation (gyro) must help, and the scale is near but below 1.
  EXPECT_LT(s.rms.norm(), s.rms_no_gyro.norm());
  EXPECT_GT(s.scale, 0.8);
  EXPECT_LT(s.scale, 1.05);
  EXPECT_LE(s.rms_fitted.norm(), s.rms.norm() + 1e-12);
}

TEST(CrazyflieFlow, ModelAgainstMocapTraj17) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj17");
  check_flight(root, "traj17", Eigen::Vector2d(0.4315, 0.4166));
}

TEST(CrazyflieFlow, ModelAgainstMocapTraj18) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj18");
  check_flight(root, "traj18", Eigen::Vector2d(0.4995, 0.468));
}

}  // namespace
}  // namespace lpvimo

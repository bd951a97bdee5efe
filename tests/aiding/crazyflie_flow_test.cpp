// The raw angular-flow model against real Crazyflie flights (UTIL 0425-traj17/18): mocap
// velocity and attitude, the IMU gyro and the ToF range give the predicted flow; the residual
// statistics and the fitted flow scale are printed and bounded. A second test estimates a
// slowly varying flow scale with the factors in Ceres (states fixed to the mocap) and measures
// whether it helps.
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lpvimo/aiding/flow_factor.hpp"
#include "lpvimo/io/dataset_reader.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

constexpr TimeNs kMs = 1000000;

// Index of the first element with stamp ≥ t.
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
  const std::size_t j = lower(gt, t, [](const GroundTruthSample& s) { return s.state.t_ns; });
  if (j == 0 || j >= gt.size()) return out;
  const NavState &a = gt[j - 1].state, &b = gt[j].state;
  if (b.t_ns - a.t_ns > 50 * kMs) return out;  // a gap in the mocap
  const double u = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  out.ok = true;
  out.p = (1 - u) * a.p_w_b + u * b.p_w_b;
  out.q = a.q_w_b.slerp(u, b.q_w_b);
  return out;
}

// One flow reading with the "true" state it is predicted from.
struct Row {
  double t_s = 0.0;
  Eigen::Vector2d z;         // measured flow [rad/s]
  Eigen::Quaterniond q_w_b;  // mocap attitude
  Eigen::Vector3d v_w;       // mocap velocity (central difference over ±50 ms)
  Eigen::Vector3d omega;     // gyro averaged over the frame
  double d_m = 0.0;          // ToF range
};

struct Flight {
  FlowMount mount;
  std::vector<Row> rows;
};

Flight load_flight(const std::string& root) {
  const DatasetReader reader(root);
  const auto& gt = reader.ground_truth();
  const auto& imu = reader.imu();
  const auto& range = reader.range();
  Flight flight;
  flight.mount = FlowMount::from(reader.calib().flow->base.T_b_s, FlowViewAxis::kMinusZ);
  const TimeNs t0 = reader.flow().front().t_ns;
  for (const FlowSample& f : reader.flow()) {
    const TimeNs t = f.t_ns;
    // ToF range at t (linear between neighbours less than 100 ms apart).
    const std::size_t r = lower(range, t, [](const RangeSample& s) { return s.t_ns; });
    if (r == 0 || r >= range.size() || range[r].t_ns - range[r - 1].t_ns > 100 * kMs) continue;
    const double ur = static_cast<double>(t - range[r - 1].t_ns) /
                      static_cast<double>(range[r].t_ns - range[r - 1].t_ns);
    const double d = (1 - ur) * range[r - 1].range_m + ur * range[r].range_m;
    if (d < 0.3) continue;  // in flight only (as the calibration's checks)
    const GtAt g0 = gt_at(gt, t), gm = gt_at(gt, t - 50 * kMs), gp = gt_at(gt, t + 50 * kMs);
    if (!g0.ok || !gm.ok || !gp.ok) continue;
    const auto imu_stamp = [](const ImuSample& s) { return s.t_ns; };
    const std::size_t i0 = lower(imu, t - 10 * kMs, imu_stamp), i1 = lower(imu, t, imu_stamp);
    if (i1 <= i0 || i1 >= imu.size()) continue;
    Row row;
    row.t_s = 1e-9 * static_cast<double>(t - t0);
    row.z = Eigen::Vector2d(f.flow_x_radps, f.flow_y_radps);
    row.q_w_b = g0.q;
    row.v_w = (gp.p - gm.p) / 0.1;
    row.omega.setZero();
    for (std::size_t i = i0; i < i1; ++i) row.omega += imu[i].gyro_radps;
    row.omega /= static_cast<double>(i1 - i0);
    row.d_m = d;
    flight.rows.push_back(row);
  }
  return flight;
}

// Prediction at scale k; `gyro` = false drops the rotation compensation, `translation` = false
// the translational part.
Eigen::Vector2d predict(const Flight& f, const Row& r, double k, bool gyro = true,
                        bool translation = true) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  return predict_angular_flow(f.mount, r.q_w_b.toRotationMatrix(), translation ? r.v_w : zero,
                              gyro ? r.omega : zero, zero, r.d_m, k)
      .z;
}

struct Fit {  // least-squares slope of y on x through the origin
  double sxy = 0, sxx = 0;
  void add(double x, double y) { sxy += x * y, sxx += x * x; }
  double slope() const { return sxx > 0 ? sxy / sxx : 0.0; }
};

// rms of the residual z − k(t)·pred, raw and as 0.1 s block means (which averages out the
// PMW3901's count quantisation and shows the scale error).
struct Rms {
  Eigen::Vector2d raw = Eigen::Vector2d::Zero();
  double smoothed = 0.0;
};

template <typename ScaleOf>
Rms residual_rms(const Flight& f, ScaleOf scale_of, bool gyro = true) {
  Rms out;
  Eigen::Vector2d block = Eigen::Vector2d::Zero();
  int in_block = 0, blocks = 0;
  double first_t = f.rows.front().t_s;
  for (const Row& r : f.rows) {
    const Eigen::Vector2d e = r.z - predict(f, r, scale_of(r), gyro);
    out.raw += e.cwiseAbs2();
    if (r.t_s - first_t >= 0.1) {
      if (in_block > 0) out.smoothed += (block / in_block).squaredNorm(), ++blocks;
      block.setZero(), in_block = 0, first_t = r.t_s;
    }
    block += e, ++in_block;
  }
  out.raw = (out.raw / static_cast<double>(f.rows.size())).cwiseSqrt();
  out.smoothed = std::sqrt(out.smoothed / std::max(1, blocks) / 2.0);
  return out;
}

// `calib_rms` is the flight's own check (calib.yaml residual_rms_vs_mocap_model_rad_s), computed
// by the data conversion independently of this code.
void check_model(const std::string& root, const char* name, const Eigen::Vector2d& calib_rms) {
  const Flight f = load_flight(root);
  ASSERT_GT(f.rows.size(), 2500u);
  const auto unit = [](const Row&) { return 1.0; };
  const Rms rms = residual_rms(f, unit), rms_no_gyro = residual_rms(f, unit, false);
  Fit whole, bins[3];
  std::size_t bin_n[3] = {0, 0, 0};
  for (const Row& r : f.rows) {
    const Eigen::Vector2d full = predict(f, r, 1.0), rot = predict(f, r, 1.0, true, false);
    const double speed = r.v_w.head<2>().norm();
    const int b = speed < 0.3 ? 0 : (speed < 0.6 ? 1 : 2);
    ++bin_n[b];
    for (int a = 0; a < 2; ++a) {
      whole.add(full[a], r.z[a]);
      bins[b].add(full[a] - rot[a], r.z[a] - rot[a]);  // translational scale in this speed bin
    }
  }
  const double k = whole.slope();
  const Rms rms_k = residual_rms(f, [k](const Row&) { return k; });
  std::printf(
      "%s: n %zu, rms x/y %.4f/%.4f rad/s (0.1 s means %.4f); without gyro %.4f/%.4f "
      "(%.4f); fitted whole-flow scale %.3f -> %.4f/%.4f (%.4f); translational scale by "
      "speed <0.3 | 0.3-0.6 | >0.6 m/s: %.3f (%zu) | %.3f (%zu) | %.3f (%zu)\n",
      name, f.rows.size(), rms.raw.x(), rms.raw.y(), rms.smoothed, rms_no_gyro.raw.x(),
      rms_no_gyro.raw.y(), rms_no_gyro.smoothed, k, rms_k.raw.x(), rms_k.raw.y(), rms_k.smoothed,
      bins[0].slope(), bin_n[0], bins[1].slope(), bin_n[1], bins[2].slope(), bin_n[2]);
  // Same model, same data: the residual agrees with the conversion's check (quantisation
  // 0.2 rad/s plus the dropped frames dominate it).
  EXPECT_NEAR(rms.raw.x(), calib_rms.x(), 0.01);
  EXPECT_NEAR(rms.raw.y(), calib_rms.y(), 0.01);
  // The rotation compensation (gyro) helps, and the scale is near but below 1.
  EXPECT_LT(rms.smoothed, rms_no_gyro.smoothed);
  EXPECT_GT(k, 0.8);
  EXPECT_LT(k, 1.05);
  EXPECT_LE(rms_k.raw.squaredNorm(), rms.raw.squaredNorm() + 1e-12);  // least squares
}

// The flow scale as a state: one block per second, a random walk between them and a prior on
// the first, the angular-flow factors (Huber) with pose, velocity and gyro bias held at the mocap
// values. Returns the per-second scales.
std::vector<double> estimate_scale(const Flight& f, double sigma_rw) {
  const double span_s = f.rows.back().t_s;
  std::vector<double> k(static_cast<std::size_t>(span_s) + 1, 1.0);
  struct States {
    double pose[7], v[3], bg[3] = {0, 0, 0};
  };
  std::vector<States> states(f.rows.size());
  // The factories return shared cost functions: the problem must not delete them.
  std::vector<std::shared_ptr<ceres::CostFunction>> keep;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (std::size_t i = 0; i < f.rows.size(); ++i) {
    const Row& r = f.rows[i];
    States& s = states[i];
    const double tmp[7] = {0, 0, 0, r.q_w_b.x(), r.q_w_b.y(), r.q_w_b.z(), r.q_w_b.w()};
    std::copy(tmp, tmp + 7, s.pose);
    std::copy(r.v_w.data(), r.v_w.data() + 3, s.v);
    FlowDistance dist;
    dist.d_m = r.d_m;
    keep.push_back(make_angular_flow_factor(f.mount, r.z, r.omega, 0.45, dist, true));
    double* scale = &k[static_cast<std::size_t>(r.t_s)];
    problem.AddResidualBlock(keep.back().get(), new ceres::HuberLoss(1.5),
                             {s.pose, s.v, s.bg, scale});
    for (double* block : {s.pose, s.v, s.bg}) problem.SetParameterBlockConstant(block);
  }
  for (std::size_t j = 0; j + 1 < k.size(); ++j) {
    keep.push_back(make_flow_scale_random_walk_factor(sigma_rw, 1.0));
    problem.AddResidualBlock(keep.back().get(), nullptr, &k[j], &k[j + 1]);
  }
  keep.push_back(make_flow_scale_prior_factor(1.0, 0.2));
  problem.AddResidualBlock(keep.back().get(), nullptr, &k[0]);
  ceres::Solver::Options options;
  options.max_num_iterations = 20;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  return k;
}

void check_scale_state(const std::string& root, const char* name) {
  const Flight f = load_flight(root);
  ASSERT_GT(f.rows.size(), 2500u);
  const std::vector<double> k = estimate_scale(f, 0.02);
  const auto scale_of = [&k](const Row& r) { return k[static_cast<std::size_t>(r.t_s)]; };
  const Rms with = residual_rms(f, scale_of);
  const Rms without = residual_rms(f, [](const Row&) { return 1.0; });
  const auto [lo, hi] = std::minmax_element(k.begin(), k.end());
  std::printf(
      "%s scale state (1/s, rw 0.02/sqrt(s)): k in [%.3f, %.3f] over %zu s; rms x/y "
      "%.4f/%.4f (0.1 s means %.4f) vs k = 1: %.4f/%.4f (%.4f)\n",
      name, *lo, *hi, k.size(), with.raw.x(), with.raw.y(), with.smoothed, without.raw.x(),
      without.raw.y(), without.smoothed);
  EXPECT_GT(*lo, 0.6);
  EXPECT_LT(*hi, 1.2);
  EXPECT_LT(with.smoothed, without.smoothed);
}

// The accelerometer's in-flight error as the IMU factor sees it: over windows of T seconds in
// flight (ToF > 0.3 m), Δv_imu = Σ(R_mocap·a − g)·δt against the mocap's Δv (±50 ms central
// differences). Prints per axis the mean (the offset, m/s²) and the spread of the difference
// as a white-noise density std/√T [m/s²/√Hz]; a density that grows with T is a wandering bias.
void accelerometer_statistics(const std::string& root, const char* name) {
  const DatasetReader reader(root);
  const auto& gt = reader.ground_truth();
  const auto& imu = reader.imu();
  const auto& range = reader.range();
  const Eigen::Vector3d g(0, 0, -9.81);
  for (const double T : {0.1, 0.5, 1.0}) {
    std::vector<Eigen::Vector3d> diff;
    const TimeNs step = static_cast<TimeNs>(T * 1e9);
    for (TimeNs t = imu.front().t_ns + 2000 * kMs; t + step < imu.back().t_ns - 2000 * kMs;
         t += step) {
      const std::size_t r = lower(range, t, [](const RangeSample& s) { return s.t_ns; });
      if (r == 0 || r >= range.size() || range[r - 1].range_m < 0.3) continue;
      const GtAt a0 = gt_at(gt, t - 50 * kMs), a1 = gt_at(gt, t + 50 * kMs);
      const GtAt b0 = gt_at(gt, t + step - 50 * kMs), b1 = gt_at(gt, t + step + 50 * kMs);
      if (!a0.ok || !a1.ok || !b0.ok || !b1.ok) continue;
      const Eigen::Vector3d dv_mocap = (b1.p - b0.p) / 0.1 - (a1.p - a0.p) / 0.1;
      Eigen::Vector3d dv_imu = Eigen::Vector3d::Zero();
      bool ok = true;
      const std::size_t i0 = lower(imu, t, [](const ImuSample& s) { return s.t_ns; });
      for (std::size_t i = i0; i + 1 < imu.size() && imu[i].t_ns < t + step; ++i) {
        const GtAt q = gt_at(gt, imu[i].t_ns);
        if (!q.ok) {
          ok = false;
          break;
        }
        dv_imu +=
            (q.q * imu[i].acc_mps2 + g) * 1e-9 * static_cast<double>(imu[i + 1].t_ns - imu[i].t_ns);
      }
      if (ok) diff.push_back(dv_imu - dv_mocap);
    }
    ASSERT_GT(diff.size(), 20u);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), var = Eigen::Vector3d::Zero();
    for (const auto& d : diff) mean += d;
    mean /= static_cast<double>(diff.size());
    for (const auto& d : diff) var += (d - mean).cwiseAbs2();
    var /= static_cast<double>(diff.size());
    const Eigen::Vector3d density = var.cwiseSqrt() / std::sqrt(T);
    std::printf(
        "%s accelerometer vs mocap, T = %.1f s (n %zu): offset %.3f/%.3f/%.3f m/s2, "
        "density %.4f/%.4f/%.4f m/s2/sqrt(Hz)\n",
        name, T, diff.size(), mean.x() / T, mean.y() / T, mean.z() / T, density.x(), density.y(),
        density.z());
  }
}

TEST(CrazyflieFlow, AccelerometerInFlightTraj17) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj17");
  accelerometer_statistics(root, "traj17");
}

TEST(CrazyflieFlow, AccelerometerInFlightTraj1) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj1");
  accelerometer_statistics(root, "traj1");
}

TEST(CrazyflieFlow, ModelAgainstMocapTraj17) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj17");
  check_model(root, "traj17", Eigen::Vector2d(0.4315, 0.4166));
}

TEST(CrazyflieFlow, ModelAgainstMocapTraj18) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj18");
  check_model(root, "traj18", Eigen::Vector2d(0.4995, 0.468));
}

TEST(CrazyflieFlow, ScaleStateTraj17) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj17");
  check_scale_state(root, "traj17");
}

TEST(CrazyflieFlow, ScaleStateTraj18) {
  LPVIMO_REQUIRE_DATA(root, "util/0425-traj18");
  check_scale_state(root, "traj18");
}

}  // namespace
}  // namespace lpvimo

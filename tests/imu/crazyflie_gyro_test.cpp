// Real data, second source: Crazyflie 2.1 flights (UTIL 0425-traj17/18, BMI088 at ~950 Hz,
// mocap at ~280 Hz). Gyro-only rotation prediction over 1 s windows against the mocap with the
// error model chosen on EuRoC (error_model.hpp) applied to this IMU's datasheet density.
// The mocap orientation is itself noisy (≈ 0.2° per pose, far above its quantisation), so its
// noise is measured separately from consecutive mocap poses (3.6 ms apart, where the gyro's own
// error is negligible) and added to both ends; the 1 s check then tests the model's growth.
// Gyro bias: removed by the firmware at start-up, taken as zero.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>

#include "asl_csv.hpp"
#include "error_model.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/imu/preintegration.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

struct RotationWindows {
  std::vector<Eigen::Vector3d> errors;  // Log(ΔR_imuᵀ·R_iᵀ·R_j) [rad]
  std::vector<Eigen::Matrix3d> cov;     // gyro part of the preintegrated covariance
};

// Windows starting at every `stride`-th mocap pose, ending at the first pose ≥ window_s later
// (window_s = 0: the next pose).
RotationWindows rotation_windows(const std::vector<ImuSample>& imu, const std::vector<NavState>& gt,
                                 const PreintegrationParams& params, double window_s,
                                 size_t stride) {
  RotationWindows w;
  size_t j = 0;
  for (size_t i = 0; i < gt.size(); i += stride) {
    if (gt[i].t_ns < imu.front().t_ns) continue;
    j = std::max(j, i + 1);
    while (j < gt.size() && gt[j].t_ns < gt[i].t_ns + s_to_ns(window_s)) ++j;
    if (j >= gt.size() || gt[j].t_ns > imu.back().t_ns) break;
    ImuPreintegration pim(params, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    pim.add_range(imu, gt[i].t_ns, gt[j].t_ns);
    w.errors.push_back(
        so3_log(pim.deltas().R.transpose() * gt[i].R_w_b().transpose() * gt[j].R_w_b()));
    w.cov.push_back(pim.covariance().block<3, 3>(3, 3));
  }
  return w;
}

double mean_nees(const RotationWindows& w, double ref_var) {
  double sum = 0.0;
  for (size_t k = 0; k < w.errors.size(); ++k) {
    const Eigen::Matrix3d S = w.cov[k] + 2.0 * ref_var * Eigen::Matrix3d::Identity();
    sum += w.errors[k].dot(S.ldlt().solve(w.errors[k]));
  }
  return sum / w.errors.size();
}

// Per-axis variance of the errors (mean |e|²/3) and of the gyro model (mean tr(Σ)/3).
double error_var(const RotationWindows& w) {
  double e2 = 0.0;
  for (const Eigen::Vector3d& e : w.errors) e2 += e.squaredNorm();
  return e2 / (3.0 * w.errors.size());
}
double model_var(const RotationWindows& w) {
  double tr = 0.0;
  for (const Eigen::Matrix3d& c : w.cov) tr += c.trace();
  return tr / (3.0 * w.cov.size());
}

void check_flight(const std::string& name, const std::string& dir) {
  const ConfigReader calib = test::read_yaml_file(dir + "/calib.yaml");
  ImuNoiseParams datasheet;
  calib.section("sensors").section("imu0").require("gyroscope_noise_density",
                                                   datasheet.gyro_noise_density);
  const std::vector<ImuSample> imu = test::read_asl_imu(dir + "/imu0/data.csv");
  const std::vector<NavState> gt =
      test::read_asl_groundtruth(dir + "/state_groundtruth_estimate0/data.csv");
  ASSERT_GT(imu.size(), 30000u);
  ASSERT_GT(gt.size(), 9000u);

  PreintegrationParams model;
  model.noise = test::inflated_model(datasheet);
  PreintegrationParams sheet;
  sheet.noise = datasheet;
  // Mocap noise per pose and axis, from consecutive poses: half the excess variance.
  const RotationWindows consecutive = rotation_windows(imu, gt, model, 0.0, 5);
  const double ref_var = 0.5 * std::max(0.0, error_var(consecutive) - model_var(consecutive));
  const RotationWindows one_s = rotation_windows(imu, gt, model, 1.0, 25);
  const RotationWindows one_s_sheet = rotation_windows(imu, gt, sheet, 1.0, 25);
  std::vector<double> deg;
  for (const auto& e : one_s.errors) deg.push_back(e.norm() * 180.0 / M_PI);
  const double nees = mean_nees(one_s, ref_var);
  const double nees_sheet = mean_nees(one_s_sheet, ref_var);
  // What the growth from consecutive poses to 1 s implies for the gyro density.
  const double implied_density = std::sqrt(std::max(0.0, error_var(one_s) - 2.0 * ref_var) / 1.0);
  std::printf(
      "Crazyflie %s: mocap noise %.3f deg per pose and axis (%zu consecutive pairs)\n"
      "  gyro-only 1 s rotation (%zu windows): median %.3f deg p95 %.3f deg | mean NEES(3) "
      "%.2f with the model (gyro x8 datasheet = %.2e rad/s/sqrt(Hz)), %.2f with the datasheet "
      "density\n  implied gyro error density from the 1 s growth: %.2e rad/s/sqrt(Hz) (%.1fx "
      "datasheet; includes any residual bias)\n",
      name.c_str(), std::sqrt(ref_var) * 180.0 / M_PI, consecutive.errors.size(),
      one_s.errors.size(), percentile(deg, 0.5), percentile(deg, 0.95), nees,
      model.noise.gyro_noise_density, nees_sheet, implied_density,
      implied_density / datasheet.gyro_noise_density);
  EXPECT_GT(one_s.errors.size(), 300u);
  EXPECT_LT(percentile(deg, 0.5), 1.0);
  EXPECT_LT(percentile(deg, 0.95), 2.5);
  EXPECT_GT(nees, 0.5 * 3);
  EXPECT_LT(nees, 2.0 * 3);
}

TEST(CrazyflieGyro, RotationPredictionAgainstMocapTraj17) {
  LPVIMO_REQUIRE_DATA(dir, "util/0425-traj17");
  check_flight("0425-traj17", dir);
}

TEST(CrazyflieGyro, RotationPredictionAgainstMocapTraj18) {
  LPVIMO_REQUIRE_DATA(dir, "util/0425-traj18");
  check_flight("0425-traj18", dir);
}

}  // namespace
}  // namespace lpvimo

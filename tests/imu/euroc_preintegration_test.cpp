// Real data: EuRoC V1_01 (ADIS16448 at 200 Hz, vicon2gt ground truth with velocity and biases
// at 20 Hz). Preintegrates between ground-truth states 1 s apart over the whole flight with the
// ground-truth biases, predicts each next state and checks errors and covariance consistency.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>

#include "asl_csv.hpp"
#include "error_model.hpp"
#include "lpvimo/imu/imu_factor.hpp"
#include "lpvimo/imu/preintegration.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

struct WindowStats {
  int n = 0;
  double median_p_m, p95_p_m, median_v_mps, p95_v_mps, median_R_deg, p95_R_deg;
  double nees9 = 0, nees_p = 0, nees_R = 0, nees_v = 0;  // means
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

// Every ground-truth state i with its successor i + gt_step (20 → 1 s at 20 Hz).
WindowStats evaluate(const std::vector<ImuSample>& imu, const std::vector<NavState>& gt,
                     const PreintegrationParams& params, size_t gt_step) {
  std::vector<double> ep, ev, eR;
  WindowStats s;
  for (size_t i = 0; i + gt_step < gt.size(); ++i) {
    const NavState& si = gt[i];
    const NavState& sj = gt[i + gt_step];
    ImuPreintegration pim(params, si.b_a, si.b_g);
    pim.add_range(imu, si.t_ns, sj.t_ns);
    const Eigen::Matrix<double, 9, 1> r = imu_residual(pim, si, sj).head<9>();
    ep.push_back(r.segment<3>(0).norm());
    eR.push_back(r.segment<3>(3).norm() * 180.0 / M_PI);
    ev.push_back(r.segment<3>(6).norm());
    const Matrix15d& P = pim.covariance();
    s.nees9 += r.dot(P.topLeftCorner<9, 9>().ldlt().solve(r));
    for (auto [k, sum] : {std::pair<int, double*>{0, &s.nees_p}, {3, &s.nees_R}, {6, &s.nees_v}}) {
      const Eigen::Vector3d e = r.segment<3>(k);
      *sum += e.dot(P.block<3, 3>(k, k).ldlt().solve(e));
    }
  }
  s.n = static_cast<int>(ep.size());
  s.median_p_m = percentile(ep, 0.5);
  s.p95_p_m = percentile(ep, 0.95);
  s.median_v_mps = percentile(ev, 0.5);
  s.p95_v_mps = percentile(ev, 0.95);
  s.median_R_deg = percentile(eR, 0.5);
  s.p95_R_deg = percentile(eR, 0.95);
  for (double* m : {&s.nees9, &s.nees_p, &s.nees_R, &s.nees_v}) *m /= s.n;
  return s;
}

void print(const char* name, const WindowStats& s) {
  std::printf(
      "EuRoC V1_01, %d windows of 1 s, %s:\n  position median %.2f cm p95 %.2f cm | velocity "
      "median %.2f cm/s p95 %.2f cm/s | rotation median %.3f deg p95 %.3f deg\n  mean NEES(9) "
      "%.2f [position %.2f, rotation %.2f, velocity %.2f of 3]\n",
      s.n, name, 100 * s.median_p_m, 100 * s.p95_p_m, 100 * s.median_v_mps, 100 * s.p95_v_mps,
      s.median_R_deg, s.p95_R_deg, s.nees9, s.nees_p, s.nees_R, s.nees_v);
}

TEST(EurocPreintegration, OneSecondPredictionsOverWholeFlight) {
  LPVIMO_REQUIRE_DATA(dir, "euroc_v101/mav0");
  const std::vector<ImuSample> imu = test::read_asl_imu(dir + "/imu0/data.csv");
  bool has_vb = false;
  const std::vector<NavState> gt =
      test::read_asl_groundtruth(dir + "/state_groundtruth_estimate0/data.csv", &has_vb);
  ASSERT_TRUE(has_vb);
  ASSERT_EQ(gt.size(), 2895u);
  const ConfigReader yaml = test::read_yaml_file(dir + "/imu0/sensor.yaml");
  ImuNoiseParams datasheet;
  yaml.require("gyroscope_noise_density", datasheet.gyro_noise_density);
  yaml.require("accelerometer_noise_density", datasheet.acc_noise_density);
  yaml.require("gyroscope_random_walk", datasheet.gyro_bias_random_walk);
  yaml.require("accelerometer_random_walk", datasheet.acc_bias_random_walk);

  PreintegrationParams model;
  model.noise = test::inflated_model(datasheet);
  const WindowStats s = evaluate(imu, gt, model, 20);
  print("error model (acc x12, gyro x8 datasheet)", s);
  PreintegrationParams sheet;
  sheet.noise = datasheet;
  const WindowStats d = evaluate(imu, gt, sheet, 20);
  print("datasheet densities", d);

  EXPECT_EQ(s.n, 2875);
  // Errors (an independent midpoint integration gives 2.4 cm, 4.5 cm/s, 0.11°).
  EXPECT_LT(s.median_p_m, 0.03);
  EXPECT_LT(s.p95_p_m, 0.05);
  EXPECT_LT(s.median_v_mps, 0.06);
  EXPECT_LT(s.p95_v_mps, 0.09);
  EXPECT_LT(s.median_R_deg, 0.15);
  EXPECT_LT(s.p95_R_deg, 0.3);
  // Consistency: mean NEES within [0.5, 2] × dimension, overall and per block.
  EXPECT_GT(s.nees9, 0.5 * 9);
  EXPECT_LT(s.nees9, 2.0 * 9);
  for (double block : {s.nees_p, s.nees_R, s.nees_v}) {
    EXPECT_GT(block, 0.5 * 3);
    EXPECT_LT(block, 2.0 * 3);
  }
  // The datasheet densities alone are far too optimistic for these errors.
  EXPECT_GT(d.nees9, 20.0 * 9);
}

}  // namespace
}  // namespace lpvimo

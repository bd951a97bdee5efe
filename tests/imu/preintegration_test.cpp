#include "lpvimo/imu/preintegration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "imu_test_util.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/imu/imu_factor.hpp"
#include "lpvimo/imu/preintegration_reference.hpp"
#include "numeric_diff.hpp"

namespace lpvimo {
namespace {

using test::lively_trajectory;
using test::preintegrate;
using test::true_state;

struct Errors {
  double p_m = 0, v_mps = 0, R_rad = 0;
};

// Largest prediction error over 1 s windows of noise-free motion at `rate_hz`.
Errors noise_free_errors(double rate_hz) {
  const SmoothRandomTrajectory traj(lively_trajectory(6.0, 5));
  ImuSimulatorConfig sc;
  sc.rate_hz = rate_hz;
  const SimulatedImu imu = ImuSimulator(sc).simulate(traj);
  PreintegrationParams params;
  const size_t n = static_cast<size_t>(rate_hz);
  Errors e;
  for (size_t i = 0; i + n < imu.ideal.size(); i += n / 2) {
    const ImuPreintegration pim = preintegrate(params, imu.ideal, i, i + n, {0, 0, 0}, {0, 0, 0});
    const NavState truth_j = traj.state_at(imu.ideal[i + n].t_ns);
    const NavState pred = pim.predict(traj.state_at(imu.ideal[i].t_ns));
    e.p_m = std::max(e.p_m, (pred.p_w_b - truth_j.p_w_b).norm());
    e.v_mps = std::max(e.v_mps, (pred.v_w - truth_j.v_w).norm());
    e.R_rad = std::max(e.R_rad, quat_log(truth_j.q_w_b.conjugate() * pred.q_w_b).norm());
  }
  return e;
}

TEST(Preintegration, NoiseFreeMotionIsReproducedWithSecondOrderConvergence) {
  const Errors e200 = noise_free_errors(200.0);
  const Errors e400 = noise_free_errors(400.0);
  const Errors e1k = noise_free_errors(1000.0);
  std::printf(
      "noise-free 1 s windows, 200 Hz: %.3g m %.3g m/s %.3g rad; 400 Hz: %.3g %.3g %.3g; "
      "1 kHz: %.3g %.3g %.3g\n",
      e200.p_m, e200.v_mps, e200.R_rad, e400.p_m, e400.v_mps, e400.R_rad, e1k.p_m, e1k.v_mps,
      e1k.R_rad);
  // Worst case over the windows of a lively flight (≈ 3 m/s², 1 rad/s).
  EXPECT_LT(e200.p_m, 5e-4);
  EXPECT_LT(e200.v_mps, 1e-3);
  EXPECT_LT(e200.R_rad, 5e-5);
  EXPECT_LT(e1k.p_m, 2e-5);
  EXPECT_LT(e1k.v_mps, 4e-5);
  EXPECT_LT(e1k.R_rad, 2e-6);
  // Midpoint rule: halving the step divides the error by ≈ 4.
  EXPECT_LT(e400.p_m, 0.35 * e200.p_m);
  EXPECT_LT(e400.v_mps, 0.35 * e200.v_mps);
  EXPECT_LT(e400.R_rad, 0.35 * e200.R_rad);
}

TEST(Preintegration, BlockStructuredPropagationMatchesDenseReference) {
  const SmoothRandomTrajectory traj(lively_trajectory(2.0, 9));
  ImuSimulatorConfig sc;
  sc.seed = 4;
  const SimulatedImu imu = ImuSimulator(sc).simulate(traj);
  PreintegrationParams params;
  params.noise = params.noise.scaled(10.0);
  const Eigen::Vector3d b_a(0.1, -0.05, 0.2), b_g(0.01, 0.02, -0.03);
  const ImuPreintegration pim = preintegrate(params, imu.noisy, 0, 300, b_a, b_g);
  DensePreintegrationReference ref(params, b_a, b_g);
  for (size_t k = 0; k <= 300; ++k) ref.add(imu.noisy[k]);
  EXPECT_LT(test::max_relative_error(pim.covariance() / pim.covariance().norm(),
                                     ref.covariance() / ref.covariance().norm()),
            1e-12);
  EXPECT_LT(test::max_relative_error(pim.bias_jacobian(), ref.bias_jacobian()), 1e-12);
  EXPECT_LT((pim.deltas().p - ref.deltas().p).norm(), 1e-14);
  // Symmetric and positive definite.
  EXPECT_LT((pim.covariance() - pim.covariance().transpose()).norm(),
            1e-15 * pim.covariance().norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix15d>(pim.covariance()).eigenvalues().minCoeff(),
            0.0);
}

// The bias Jacobians equal numeric derivatives of the re-integrated deltas, and the first-order
// correction tracks re-integration with a second-order error.
TEST(Preintegration, BiasCorrectionMatchesReintegration) {
  const SmoothRandomTrajectory traj(lively_trajectory(2.0, 2));
  const SimulatedImu imu = ImuSimulator(ImuSimulatorConfig{}).simulate(traj);
  PreintegrationParams params;
  const Eigen::Vector3d b_a0(0.05, 0.1, -0.1), b_g0(0.005, -0.01, 0.02);
  const ImuPreintegration pim = preintegrate(params, imu.noisy, 0, 200, b_a0, b_g0);
  const ImuDeltas d0 = pim.deltas();
  auto deltas_at = [&](const Eigen::VectorXd& db) {
    ImuPreintegration p = pim;
    p.reintegrate(b_a0 + db.head<3>(), b_g0 + db.tail<3>());
    const ImuDeltas d = p.deltas();
    Eigen::VectorXd out(9);
    out << d.p - d0.p, so3_log(d0.R.transpose() * d.R), d.v - d0.v;
    return out;
  };
  const Eigen::MatrixXd J_num = test::numeric_jacobian(deltas_at, 6, 1e-5);
  EXPECT_LT(test::max_relative_error(pim.bias_jacobian(), J_num), 1e-7);

  for (double scale : {0.02, 0.1}) {
    const Eigen::Vector3d db_a = scale * Eigen::Vector3d(1.0, -0.5, 0.8);
    const Eigen::Vector3d db_g = scale * Eigen::Vector3d(-0.05, 0.1, 0.08);
    const ImuDeltas corr = pim.corrected_deltas(b_a0 + db_a, b_g0 + db_g);
    ImuPreintegration re = pim;
    re.reintegrate(b_a0 + db_a, b_g0 + db_g);
    const ImuDeltas full = re.deltas();
    const double err_p = (corr.p - full.p).norm(), err_v = (corr.v - full.v).norm();
    const double err_R = so3_log(corr.R.transpose() * full.R).norm();
    const double shift_p = (full.p - d0.p).norm(),
                 shift_R = so3_log(d0.R.transpose() * full.R).norm();
    std::printf(
        "bias step x%.2f: correction error %.2e m %.2e m/s %.2e rad (shift %.2e m %.2e rad)\n",
        scale, err_p, err_v, err_R, shift_p, shift_R);
    // First order: the remaining error is a small fraction of the shift, shrinking with it.
    EXPECT_LT(err_p, 0.02 * scale * shift_p / 0.1);
    EXPECT_LT(err_R, 0.02 * scale * shift_R / 0.1);
  }
}

TEST(Preintegration, ReintegratesOnlyBeyondThreshold) {
  const SmoothRandomTrajectory traj(lively_trajectory(1.0, 3));
  const SimulatedImu imu = ImuSimulator(ImuSimulatorConfig{}).simulate(traj);
  PreintegrationParams params;
  ImuPreintegration pim = preintegrate(params, imu.noisy, 0, 100, {0, 0, 0}, {0, 0, 0});
  EXPECT_FALSE(pim.reintegrate_if_needed({0.05, 0, 0}, {0, 0.005, 0}));
  EXPECT_EQ(pim.acc_bias_lin(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(pim.reintegrate_if_needed({0, 0, 0}, {0, 0.02, 0}));
  EXPECT_EQ(pim.gyro_bias_lin(), Eigen::Vector3d(0, 0.02, 0));
  const ImuPreintegration direct = preintegrate(params, imu.noisy, 0, 100, {0, 0, 0}, {0, 0.02, 0});
  EXPECT_LT((pim.deltas().p - direct.deltas().p).norm(), 1e-15);
  EXPECT_LT((pim.covariance() - direct.covariance()).norm(), 1e-15);
}

// Noisy motion over many seeds: the mean NEES of the 15-dim residual at the true states lies in
// the χ² 95 % band, for the white noise and the bias random walk together.
TEST(Preintegration, MeanNeesOverSeedsIsInChiSquareBand) {
  const int n_seeds = 300;
  PreintegrationParams params;
  params.noise.gyro_bias_random_walk *= 50.0;  // make the bias walk visible over 1 s
  params.noise.acc_bias_random_walk *= 10.0;
  double nees_sum = 0.0, nees_rot_sum = 0.0;
  for (int s = 0; s < n_seeds; ++s) {
    const SmoothRandomTrajectory traj(lively_trajectory(1.0, 1000 + s));
    ImuSimulatorConfig sc;
    sc.noise = params.noise;
    sc.seed = 77 + s;
    sc.initial_acc_bias = Eigen::Vector3d(0.1, -0.1, 0.05);
    sc.initial_gyro_bias = Eigen::Vector3d(-0.01, 0.02, 0.005);
    const SimulatedImu imu = ImuSimulator(sc).simulate(traj);
    const size_t j = imu.noisy.size() - 1;
    const ImuPreintegration pim =
        preintegrate(params, imu.noisy, 0, j, imu.acc_bias[0], imu.gyro_bias[0]);
    const Vector15d r = imu_residual(pim, true_state(traj, imu, 0), true_state(traj, imu, j));
    nees_sum += r.dot(pim.covariance().ldlt().solve(r));
    const Eigen::Vector3d r_rot = r.segment<3>(3);
    nees_rot_sum += r_rot.dot(pim.covariance().block<3, 3>(3, 3).ldlt().solve(r_rot));
  }
  const auto band15 = test::chi2_mean_band95(15, n_seeds);
  const auto band3 = test::chi2_mean_band95(3, n_seeds);
  std::printf(
      "mean NEES over %d seeds: %.3f (15 dof, band [%.3f, %.3f]); rotation %.3f ([%.3f, %.3f])\n",
      n_seeds, nees_sum / n_seeds, band15.first, band15.second, nees_rot_sum / n_seeds, band3.first,
      band3.second);
  EXPECT_GT(nees_sum / n_seeds, band15.first);
  EXPECT_LT(nees_sum / n_seeds, band15.second);
  EXPECT_GT(nees_rot_sum / n_seeds, band3.first);
  EXPECT_LT(nees_rot_sum / n_seeds, band3.second);
}

TEST(Preintegration, AddRangeInterpolatesEnds) {
  const SmoothRandomTrajectory traj(lively_trajectory(2.0, 6));
  const SimulatedImu imu = ImuSimulator(ImuSimulatorConfig{}).simulate(traj);
  PreintegrationParams params;
  const TimeNs t_i = imu.ideal[10].t_ns + 1'234'567, t_j = imu.ideal[250].t_ns + 3'000'001;
  ImuPreintegration pim(params, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  pim.add_range(imu.ideal, t_i, t_j);
  EXPECT_EQ(pim.t_i_ns(), t_i);
  EXPECT_EQ(pim.t_j_ns(), t_j);
  const NavState pred = pim.predict(traj.state_at(t_i));
  const NavState truth = traj.state_at(t_j);
  EXPECT_LT((pred.p_w_b - truth.p_w_b).norm(), 2e-4);
  EXPECT_LT(quat_log(truth.q_w_b.conjugate() * pred.q_w_b).norm(), 5e-5);
  // Two consecutive ranges equal one.
  const TimeNs t_m = imu.ideal[120].t_ns + 777;
  ImuPreintegration split(params, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  split.add_range(imu.ideal, t_i, t_m);
  split.add_range(imu.ideal, t_m, t_j);
  EXPECT_EQ(split.samples().size(), pim.samples().size() + 1);
  EXPECT_LT((split.deltas().p - pim.deltas().p).norm(), 1e-9);
  ImuPreintegration other(params, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_THROW(other.add_range(imu.ideal, t_i, imu.ideal.back().t_ns + 1), InputError);
}

// add_range's interpolated ends split a raw gap: samples at 0 and 0.15 s with the 0.1 s limit,
// ranges [0, 0.075] and [0.075, 0.15] s made two 0.075 s steps that each passed add()'s check.
// Consecutive ranges must throw exactly when the one range over their union does.
TEST(Preintegration, ConsecutiveRangesDoNotSplitARawGap) {
  const auto stream = test::constant_samples_at;
  PreintegrationParams params;
  ASSERT_EQ(params.max_sample_gap_s, 0.1);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const std::vector<ImuSample> gappy = stream({0.0, 0.15});
  {
    ImuPreintegration pim(params, zero, zero);
    EXPECT_THROW(pim.add_range(gappy, 0, s_to_ns(0.15)), InputError);
  }
  {
    ImuPreintegration pim(params, zero, zero);
    pim.add_range(gappy, 0, s_to_ns(0.075));  // 0.075 s into the gap: fine so far
    EXPECT_THROW(pim.add_range(gappy, s_to_ns(0.075), s_to_ns(0.15)), InputError);
  }
  {
    ImuPreintegration pim(params, zero, zero);  // three pieces, the last one inside the gap
    pim.add_range(gappy, 0, s_to_ns(0.04));
    pim.add_range(gappy, s_to_ns(0.04), s_to_ns(0.08));
    EXPECT_THROW(pim.add_range(gappy, s_to_ns(0.08), s_to_ns(0.12)), InputError);
  }
  // Consecutive ranges ≡ one range, over split points in and around the gaps of a stream.
  const std::vector<ImuSample> two_gaps = stream({0.0, 0.05, 0.1, 0.3, 0.35, 0.5});
  for (const double t_m : {0.02, 0.05, 0.08, 0.12, 0.2, 0.32}) {
    for (const double t_j : {0.15, 0.19, 0.25, 0.3, 0.35, 0.42, 0.5}) {
      if (t_j <= t_m) continue;
      const auto throws = [&](std::vector<double> ends) {
        ImuPreintegration pim(params, zero, zero);
        try {
          for (size_t k = 1; k < ends.size(); ++k) {
            pim.add_range(two_gaps, s_to_ns(ends[k - 1]), s_to_ns(ends[k]));
          }
        } catch (const InputError&) {
          return true;
        }
        return false;
      };
      EXPECT_EQ(throws({0.0, t_m, t_j}), throws({0.0, t_j}))
          << "split at " << t_m << " s, end " << t_j << " s";
    }
  }
  // A gap outside the range is no error, nor one at the limit.
  ImuPreintegration ok(params, zero, zero);
  EXPECT_NO_THROW(ok.add_range(stream({0.0, 0.05, 0.1, 0.3}), s_to_ns(0.01), s_to_ns(0.1)));
  ImuPreintegration at_limit(params, zero, zero);
  EXPECT_NO_THROW(at_limit.add_range(stream({0.0, 0.1}), s_to_ns(0.05), s_to_ns(0.1)));
}

TEST(Preintegration, RejectsBadSamples) {
  PreintegrationParams params;
  ImuPreintegration pim(params, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  ImuSample s;
  s.t_ns = 1000;
  pim.add(s);
  EXPECT_THROW(pim.add(s), InputError);  // same stamp
  s.t_ns = 1000 + s_to_ns(0.5);
  EXPECT_THROW(pim.add(s), InputError);  // gap above max_sample_gap_s
  s.t_ns = 2000;
  s.acc_mps2.x() = std::nan("");
  EXPECT_THROW(pim.add(s), InputError);
  const auto cfg = ConfigReader::from_string("acc_noise_density: -1", "test.yaml");
  EXPECT_THROW(PreintegrationParams::load(cfg), ConfigError);
  const auto ok = ConfigReader::from_string("acc_noise_density: 0.01\nmax_interval_s: 5", "t.yaml");
  const PreintegrationParams p = PreintegrationParams::load(ok);
  EXPECT_EQ(p.noise.acc_noise_density, 0.01);
  EXPECT_EQ(p.max_interval_s, 5.0);
}

}  // namespace
}  // namespace lpvimo

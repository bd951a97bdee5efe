#include "lpvimo/imu/imu_propagation.hpp"

#include <gtest/gtest.h>

#include "imu_test_util.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

TEST(ImuPropagation, FollowsTruthAtArbitraryStamps) {
  const SmoothRandomTrajectory traj(test::lively_trajectory(3.0, 8));
  ImuSimulatorConfig sc;
  sc.rate_hz = 400.0;
  sc.initial_acc_bias = Eigen::Vector3d(0.2, -0.1, 0.3);
  sc.initial_gyro_bias = Eigen::Vector3d(0.02, -0.01, 0.03);
  sc.noise = sc.noise.scaled(0.0);  // constant biases, no noise: only integration error remains
  const SimulatedImu imu = ImuSimulator(sc).simulate(traj);
  NavState start = traj.state_at(traj.t_begin_ns() + 1'000'000);  // between samples
  start.b_a = sc.initial_acc_bias;
  start.b_g = sc.initial_gyro_bias;
  std::vector<TimeNs> times;
  for (TimeNs dt = 317'000; dt < 2 * kNsPerSecond; dt += 123'456'789)
    times.push_back(start.t_ns + dt);
  const std::vector<NavState> out = propagate_states(start, imu.noisy, times);
  ASSERT_EQ(out.size(), times.size());
  for (size_t k = 0; k < out.size(); ++k) {
    const NavState truth = traj.state_at(times[k]);
    EXPECT_EQ(out[k].t_ns, times[k]);
    EXPECT_LT((out[k].p_w_b - truth.p_w_b).norm(), 5e-4) << k;
    EXPECT_LT((out[k].v_w - truth.v_w).norm(), 5e-4) << k;
    EXPECT_LT(quat_log(truth.q_w_b.conjugate() * out[k].q_w_b).norm(), 3e-5) << k;
    EXPECT_EQ(out[k].b_a, start.b_a);
  }
  // One query agrees with the same stamp in a batch (the batch splits steps at earlier queries,
  // which changes the result only at the rule's O(δt³) local error).
  const NavState single = propagate_state(start, imu.noisy, times[3]);
  EXPECT_LT((single.p_w_b - out[3].p_w_b).norm(), 1e-6);
}

TEST(ImuPropagation, AgreesWithPreintegrationPrediction) {
  const SmoothRandomTrajectory traj(test::lively_trajectory(2.0, 12));
  const SimulatedImu imu = ImuSimulator(ImuSimulatorConfig{}).simulate(traj);
  NavState start = traj.state_at(imu.noisy[5].t_ns);
  start.b_a = Eigen::Vector3d(0.01, 0.02, 0.03);
  const NavState prop = propagate_state(start, imu.noisy, imu.noisy[205].t_ns);
  const ImuPreintegration pim =
      test::preintegrate(PreintegrationParams{}, imu.noisy, 5, 205, start.b_a, start.b_g);
  const NavState pred = pim.predict(start);
  EXPECT_LT((prop.p_w_b - pred.p_w_b).norm(), 1e-9);
  EXPECT_LT((prop.v_w - pred.v_w).norm(), 1e-9);
  EXPECT_LT(quat_log(pred.q_w_b.conjugate() * prop.q_w_b).norm(), 1e-11);
}

TEST(ImuPropagation, RejectsUncoveredOrUnsortedStamps) {
  const SmoothRandomTrajectory traj(test::lively_trajectory(1.0, 1));
  const SimulatedImu imu = ImuSimulator(ImuSimulatorConfig{}).simulate(traj);
  const NavState start = traj.state_at(imu.ideal[0].t_ns);
  EXPECT_THROW(propagate_state(start, imu.ideal, imu.ideal.back().t_ns + 1), InputError);
  EXPECT_THROW(propagate_states(start, imu.ideal, {start.t_ns + 2000, start.t_ns + 1000}),
               InputError);
  NavState early = start;
  early.t_ns -= 1;
  EXPECT_THROW(propagate_state(early, imu.ideal, start.t_ns + 1000), InputError);
  std::vector<ImuSample> gappy = imu.ideal;
  gappy.erase(gappy.begin() + 10, gappy.begin() + 50);  // 0.2 s hole
  EXPECT_THROW(propagate_state(start, gappy, imu.ideal[80].t_ns), InputError);
}

// A query stamp inside an outage split it: samples at 0 and 0.15 s with the 0.1 s limit, and a
// query at 0.075 s, made two 0.075 s steps that each passed a per-step check. Gaps now count
// from the last raw sample (or the start), so a batch of queries throws exactly when its last
// query alone does, wherever the earlier ones fall.
TEST(ImuPropagation, QueryStampsInsideAGapDoNotSplitIt) {
  const auto stream = test::constant_samples_at;
  PropagationParams params;
  ASSERT_EQ(params.max_sample_gap_s, 0.1);
  const std::vector<ImuSample> gappy = stream({0.0, 0.15});
  NavState start;
  EXPECT_THROW(propagate_states(start, gappy, {s_to_ns(0.15)}, params), InputError);
  EXPECT_THROW(propagate_states(start, gappy, {s_to_ns(0.075), s_to_ns(0.15)}, params), InputError);
  EXPECT_THROW(propagate_states(start, gappy, {s_to_ns(0.05), s_to_ns(0.12)}, params), InputError);
  // Knots a few ms apart over a sweep into the outage (LiDAR deskew).
  std::vector<TimeNs> knots;
  for (int k = 0; k <= 30; ++k) knots.push_back(s_to_ns(0.005 * k));
  EXPECT_THROW(propagate_states(start, gappy, knots, params), InputError);

  // Batch ≡ last query alone, over starts and query sets in and around the gaps of two streams.
  for (const auto& samples : {gappy, stream({0.0, 0.05, 0.1, 0.3, 0.35})}) {
    for (const double t0 : {0.0, 0.03, 0.05, 0.1}) {
      NavState s0;
      s0.t_ns = s_to_ns(t0);
      for (const double t_last : {0.1, 0.12, 0.15, 0.19, 0.22, 0.3, 0.35}) {
        if (t_last > ns_to_s(samples.back().t_ns) + 1e-9 || t_last < t0) continue;
        bool single_throws = false;
        try {
          propagate_states(s0, samples, {s_to_ns(t_last)}, params);
        } catch (const InputError&) {
          single_throws = true;
        }
        std::vector<TimeNs> times;
        for (double t = t0; t < t_last; t += 0.013) times.push_back(s_to_ns(t));
        times.push_back(s_to_ns(t_last));
        bool batch_throws = false;
        try {
          propagate_states(s0, samples, times, params);
        } catch (const InputError&) {
          batch_throws = true;
        }
        EXPECT_EQ(batch_throws, single_throws) << "start " << t0 << " s, last query " << t_last;
      }
    }
  }
  // No error for gaps outside the span or at the limit, and the results are unchanged.
  const std::vector<ImuSample> late_gap = stream({0.0, 0.05, 0.1, 0.3});
  EXPECT_NO_THROW(propagate_states(start, late_gap, {s_to_ns(0.03), s_to_ns(0.1)}, params));
  EXPECT_NO_THROW(propagate_states(start, stream({0.0, 0.1}), {s_to_ns(0.05), s_to_ns(0.1)}));
}

}  // namespace
}  // namespace lpvimo

// The IMU-vs-flow accelerometer fault test (docs/factors.md §6.4): its false-alarm rate under
// H0 matches the configured probability, a mean shift is declared and cleared, bad input and
// bad settings are errors; and the ground-level tracker does not re-anchor when told not to.
#include "lpvimo/aiding/acc_fault_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lpvimo/aiding/ground_level_tracker.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {

constexpr TimeNs kStep = 50000000;  // 20 Hz states

// Under H0 with independent windows the statistic is χ²(2): P(T > −2 ln p) = p exactly.
TEST(AccFaultMonitor, FalseAlarmRateMatchesTheChiSquareTail) {
  AccFaultConfig c;
  c.enabled = true;
  c.window_s = 1.0;
  c.false_alarm_probability = 0.01;
  std::mt19937 rng(7);
  const double sigma = 0.2;
  std::normal_distribution<double> n(0.0, sigma);
  int exceed = 0, windows = 0;
  for (int w = 0; w < 4000; ++w) {
    AccelerometerFaultMonitor m(c);  // a fresh, independent window each time
    for (int k = 0; k < 20; ++k) m.add(k * kStep, Eigen::Vector2d(n(rng), n(rng)), sigma * sigma);
    ++windows;
    if (m.statistic() > m.declare_threshold()) ++exceed;
  }
  const double rate = static_cast<double>(exceed) / windows;
  std::printf("false alarm rate %.4f for p = %.4f (threshold T > %.2f)\n", rate,
              c.false_alarm_probability, -2.0 * std::log(c.false_alarm_probability));
  EXPECT_NEAR(rate, 0.01, 0.005);
}

// A velocity offset of the IMU prediction (0.15 m/s against 0.2 m/s per-state noise: a 3 m/s²
// accelerometer offset over 50 ms) is declared within the window and cleared after it ends.
TEST(AccFaultMonitor, DeclaresAMeanShiftAndClearsAfterIt) {
  AccFaultConfig c;
  c.enabled = true;
  AccelerometerFaultMonitor m(c);
  std::mt19937 rng(3);
  const double sigma = 0.2;
  std::normal_distribution<double> n(0.0, sigma);
  int k = 0, declared_at = -1, cleared_at = -1;
  for (; k < 100; ++k) EXPECT_FALSE(m.add(k * kStep, {n(rng), n(rng)}, sigma * sigma)) << k;
  for (; k < 200; ++k) {
    if (m.add(k * kStep, {0.15 + n(rng), n(rng)}, sigma * sigma) && declared_at < 0) {
      declared_at = k;
    }
  }
  ASSERT_GE(declared_at, 100);
  EXPECT_LE(declared_at, 120);  // within the 1 s window (20 states)
  EXPECT_TRUE(m.fault());
  for (; k < 300; ++k) {
    if (!m.add(k * kStep, {n(rng), n(rng)}, sigma * sigma) && cleared_at < 0) cleared_at = k;
  }
  ASSERT_GE(cleared_at, 200);
  EXPECT_LE(cleared_at, 225);
  EXPECT_FALSE(m.fault());
  EXPECT_EQ(m.counts().tested, 300u);
  EXPECT_EQ(m.counts().first_onset_ns, declared_at * kStep);
  EXPECT_GE(m.counts().onsets, 1u);
  std::printf("declared after %d states, cleared %d states after the shift ended, %zu onsets\n",
              declared_at - 100, cleared_at - 200, m.counts().onsets);
}

TEST(AccFaultMonitor, VerifiedOnlyAfterAFullConsistentWindow) {
  AccFaultConfig c;
  c.enabled = true;
  AccelerometerFaultMonitor m(c);
  m.add(0, {0.0, 0.0}, 0.04);
  EXPECT_FALSE(m.verified());
  for (int k = 1; k <= 20; ++k) m.add(k * kStep, {0.0, 0.0}, 0.04);
  EXPECT_TRUE(m.verified());
}

TEST(AccFaultMonitor, RejectsBadInputAndSettings) {
  AccelerometerFaultMonitor m(AccFaultConfig{});
  EXPECT_THROW(m.add(0, {NAN, 0.0}, 0.1), InputError);
  EXPECT_THROW(m.add(0, {0.0, 0.0}, 0.0), InputError);
  EXPECT_THROW(AccFaultConfig::load(ConfigReader::from_string("window_s: 0", "a.yaml")),
               ConfigError);
  EXPECT_THROW(
      AccFaultConfig::load(ConfigReader::from_string("false_alarm_probability: 1.5", "b.yaml")),
      ConfigError);
  // The clear threshold must lie below the declare threshold (hysteresis).
  EXPECT_THROW(AccFaultConfig::load(ConfigReader::from_string(
                   "false_alarm_probability: 0.1\nclear_probability: 0.01", "c.yaml")),
               ConfigError);
  const AccFaultConfig ok = AccFaultConfig::load(ConfigReader::from_string(
      "enabled: true\nwindow_s: 2\nfault_acc_bias_random_walk: 0.5\nfault_acc_noise_density: 0.6\n"
      "hold_scale_after_fault: false",
      "d.yaml"));
  EXPECT_TRUE(ok.enabled);
  EXPECT_DOUBLE_EQ(ok.window_s, 2.0);
  EXPECT_DOUBLE_EQ(ok.fault_acc_bias_random_walk, 0.5);
  EXPECT_DOUBLE_EQ(ok.fault_acc_noise_density, 0.6);
  EXPECT_FALSE(ok.hold_scale_after_fault);
  EXPECT_DOUBLE_EQ(AccFaultConfig{}.fault_acc_noise_density, 0.0);  // nominal noise by default
  EXPECT_THROW(
      AccFaultConfig::load(ConfigReader::from_string("fault_acc_noise_density: -1", "e.yaml")),
      ConfigError);
}

// With may_reanchor = false a persistent jump is fused (the state's own error), never taken as
// a ground-level change; with it the same jump re-anchors.
TEST(GroundLevelTracker, NoReanchorWhenTheCallerForbidsIt) {
  GroundLevelConfig c;
  GroundLevelTracker held(c, 0.0), free(c, 0.0);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(held.update(0.0, false), GroundLevelTracker::Decision::kFuse);
    free.update(0.0);
  }
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(held.update(0.2, false), GroundLevelTracker::Decision::kFuse);
    free.update(0.2 - free.ground_z());  // the caller's innovation against the current ground
  }
  EXPECT_EQ(held.counts().reanchors, 0u);
  EXPECT_DOUBLE_EQ(held.ground_z(), 0.0);
  EXPECT_EQ(free.counts().reanchors, 1u);
  EXPECT_NEAR(free.ground_z(), 0.2, 1e-12);
}

}  // namespace
}  // namespace lpvimo

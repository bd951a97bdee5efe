// The rescaling of a flow reading that follows dropped frames (flow_dropped_frames.hpp):
// exact values, and unbiasedness and spread over the carry-over model it assumes.
#include "lpvimo/aiding/flow_dropped_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

constexpr double kPeriodS = 0.0099;

TEST(FlowDroppedFrames, OneFrameIsLeftAlone) {
  for (double gap : {0.0, 0.6 * kPeriodS, kPeriodS, 1.45 * kPeriodS}) {
    const FlowDroppedFrames d = flow_dropped_frames(gap, kPeriodS, 5);
    EXPECT_EQ(d.frames, 1) << gap;
    EXPECT_EQ(d.rate_gain, 1.0);
    EXPECT_EQ(d.relative_sigma, 0.0);
  }
}

TEST(FlowDroppedFrames, GapInWholePeriods) {
  const FlowDroppedFrames two = flow_dropped_frames(1.96 * kPeriodS, kPeriodS, 5);  // jitter
  EXPECT_EQ(two.frames, 2);
  EXPECT_DOUBLE_EQ(two.rate_gain, 2.0 / 3.0);  // m̄ = 1.5
  EXPECT_DOUBLE_EQ(two.relative_sigma, 1.0 / (1.5 * std::sqrt(12.0)));
  const FlowDroppedFrames four = flow_dropped_frames(4.0 * kPeriodS, kPeriodS, 5);
  EXPECT_EQ(four.frames, 4);
  EXPECT_DOUBLE_EQ(four.rate_gain, 0.4);  // m̄ = 2.5
  EXPECT_DOUBLE_EQ(four.relative_sigma, 3.0 / (2.5 * std::sqrt(12.0)));
  // Beyond max_frames the gap is an outage: the reading is taken as one frame.
  EXPECT_EQ(flow_dropped_frames(6.0 * kPeriodS, kPeriodS, 5).frames, 1);
}

// r = m·r̄ with m = 1 + (n − 1)·β, β uniform: z = gain·r has mean r̄ and standard deviation
// relative_sigma·|r̄| (what the fusion adds to the reading's σ).
TEST(FlowDroppedFrames, UnbiasedWithTheStatedSpreadOverTheCarryOver) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> beta(0.0, 1.0);
  const double r_true = 0.8;  // rad/s
  for (int n : {2, 3, 5}) {
    const FlowDroppedFrames d = flow_dropped_frames(n * kPeriodS, kPeriodS, 5);
    ASSERT_EQ(d.frames, n);
    const int samples = 200000;
    double sum = 0.0, sum_sq = 0.0;
    for (int i = 0; i < samples; ++i) {
      const double z = d.rate_gain * (1.0 + (n - 1) * beta(rng)) * r_true;
      sum += z;
      sum_sq += z * z;
    }
    const double mean = sum / samples;
    const double sd = std::sqrt(sum_sq / samples - mean * mean);
    EXPECT_NEAR(mean, r_true, 4.0 * d.relative_sigma * r_true / std::sqrt(samples)) << n;
    EXPECT_NEAR(sd / (d.relative_sigma * r_true), 1.0, 0.01) << n;
    // Face value (β = 1 assumed) would be biased by m̄×.
    EXPECT_GT(mean / d.rate_gain, 1.4 * r_true);
  }
}

TEST(FlowDroppedFrames, BadInputIsRefused) {
  EXPECT_THROW(flow_dropped_frames(0.01, 0.0, 5), InputError);
  EXPECT_THROW(flow_dropped_frames(-0.01, kPeriodS, 5), InputError);
  EXPECT_THROW(flow_dropped_frames(std::nan(""), kPeriodS, 5), InputError);
}

}  // namespace
}  // namespace lpvimo

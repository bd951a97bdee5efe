// The check of a configured flow frame period against the reading gaps (frame_period_check.hpp).
#include "lpvimo/aiding/frame_period_check.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/core/time.hpp"
#include "lpvimo/io/dataset_reader.hpp"

namespace lpvimo {
namespace {

TEST(FramePeriodCheck, AStreamSlowerThanThePeriodDisprovesIt) {
  FramePeriodCheck check(0.0099, 50);  // the PMW3901's period, readings at 50 Hz
  for (int i = 0; i < 49; ++i) EXPECT_FALSE(check.add_gap(0.02)) << i;
  EXPECT_TRUE(check.add_gap(0.02));  // the verdict comes with the 50th gap
  EXPECT_TRUE(check.disproved());
  EXPECT_DOUBLE_EQ(check.min_gap_s(), 0.02);
  EXPECT_TRUE(check.add_gap(0.0099));  // and stays
}

TEST(FramePeriodCheck, DroppedFramesDoNotDisproveThePeriod) {
  FramePeriodCheck check(0.02, 50);
  // Mostly 2- and 3-frame gaps, one reading a single period (with jitter) after the previous.
  for (int i = 0; i < 100; ++i) check.add_gap(i == 37 ? 0.0212 : (i % 2 ? 0.04 : 0.06));
  EXPECT_FALSE(check.disproved());
  // Non-finite or non-positive gaps are not evidence.
  FramePeriodCheck zeros(0.02, 3);
  for (int i = 0; i < 10; ++i) zeros.add_gap(0.0);
  EXPECT_FALSE(zeros.disproved());
  EXPECT_THROW(FramePeriodCheck(0.0), InputError);
}

// The Crazyflie's logged readings (78.8 Hz on average, one in five after dropped frames) against
// the PMW3901 period of configs/imu_flow.yaml: not disproved.
TEST(FramePeriodCheck, CrazyflieFlightFitsThePmw3901Period) {
  const std::string root = "../shared/data/util/0425-traj17";
  if (!std::filesystem::is_directory(root)) {
    GTEST_SKIP() << root << " not found (run from the project root)";
  }
  const DatasetReader reader(root);
  const std::vector<FlowSample>& flow = reader.flow();
  ASSERT_GT(flow.size(), 100u);
  FramePeriodCheck check(0.0099, 50);
  for (std::size_t i = 1; i < flow.size(); ++i)
    check.add_gap(ns_to_s(flow[i].t_ns - flow[i - 1].t_ns));
  EXPECT_FALSE(check.disproved()) << "min gap " << check.min_gap_s();
}

}  // namespace
}  // namespace lpvimo

#include "lpvimo/aiding/range_at_stamp.hpp"

#include <gtest/gtest.h>

namespace lpvimo {
namespace {

// Readings at 0, 40 and 80 ms; a climb of 1 m/s from 1 m.
std::deque<RangeSample> climb() { return {{0, 1.00}, {40'000'000, 1.04}, {80'000'000, 1.08}}; }

TEST(RangeAtStamp, InterpolatesBetweenTheReadingsAroundTheStamp) {
  const std::deque<RangeSample> r = climb();
  EXPECT_NEAR(*range_at_stamp(r, 10'000'000, 0.2), 1.01, 1e-12);
  EXPECT_NEAR(*range_at_stamp(r, 40'000'000, 0.2), 1.04, 1e-12);  // on a reading
  EXPECT_NEAR(*range_at_stamp(r, 70'000'000, 0.2), 1.07, 1e-12);
  EXPECT_NEAR(*range_at_stamp(r, 0, 0.2), 1.00, 1e-12);
}

// Outside the readings, or with one neighbour too far, the one within the gap stands; with none
// within it there is no range.
TEST(RangeAtStamp, TakesTheOneNeighbourWithinTheGapOrNone) {
  const std::deque<RangeSample> r = climb();
  EXPECT_NEAR(*range_at_stamp(r, 150'000'000, 0.2), 1.08, 1e-12);   // after the last
  EXPECT_NEAR(*range_at_stamp(r, -100'000'000, 0.2), 1.00, 1e-12);  // before the first
  EXPECT_NEAR(*range_at_stamp(r, 70'000'000, 0.02), 1.08, 1e-12);   // a 30 ms off, b 10
  EXPECT_FALSE(range_at_stamp(r, 300'000'000, 0.2).has_value());
  EXPECT_FALSE(range_at_stamp({}, 0, 0.2).has_value());
}

}  // namespace
}  // namespace lpvimo

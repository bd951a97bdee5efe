// Association by stamp (evo's nearest-neighbour rule, in integer ns) and by index.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "lpvimo/core/error.hpp"
#include "lpvimo/eval/associate.hpp"
#include "test_trajectories.hpp"

namespace lpvimo {
namespace {

PoseTrajectory stamped(const std::vector<TimeNs>& stamps, const char* name) {
  PoseTrajectory t;
  t.name = name;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    t.push_back(stamps[i], SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(double(i), 0, 0)));
  }
  return t;
}

TEST(Associate, MatchesNearestWithinMaxDiffAndAppliesOffset) {
  const PoseTrajectory ref = stamped({0, 100'000'000, 200'000'000, 300'000'000}, "ref");
  // Estimate clock runs 3 ms late; one pose 40 ms away from any reference stamp.
  const PoseTrajectory est = stamped({3'000'000, 103'000'000, 243'000'000, 303'000'000}, "est");
  const Association a = associate(ref, est, {0.01, 0.0});
  EXPECT_EQ(a.ref_index, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_EQ(a.est_index, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_EQ(a.ref.size(), 3u);
  EXPECT_EQ(a.est.t_ns[2], 303'000'000);
  EXPECT_EQ(a.ref_total, 4u);

  // With the offset −3 ms the same pairs match exactly; with +8 ms they fall out (11 ms > 10 ms).
  EXPECT_EQ(associate(ref, est, {0.001, -0.003}).ref_index.size(), 3u);
  EXPECT_THROW(associate(ref, est, {0.01, 0.008}), InputError);
}

TEST(Associate, MaxDiffIsInclusiveToTheNanosecond) {
  const PoseTrajectory ref = stamped({1'000'000'000}, "ref");
  EXPECT_EQ(associate(ref, stamped({1'010'000'000}, "est"), {0.01, 0.0}).ref.size(), 1u);
  EXPECT_THROW(associate(ref, stamped({1'010'000'001}, "est"), {0.01, 0.0}), InputError);
}

TEST(Associate, ShorterTrajectoryIsWalkedAndTiesPickTheEarlierStamp) {
  // Reference at 0, 10, 20 ms; estimate only at 5 ms: equidistant from 0 and 10 → index 0.
  const PoseTrajectory ref = stamped({0, 10'000'000, 20'000'000}, "ref");
  const Association a = associate(ref, stamped({5'000'000}, "est"), {0.01, 0.0});
  EXPECT_EQ(a.ref_index, (std::vector<std::size_t>{0}));
  // The longer estimate: each of the 2 reference poses finds its nearest estimate pose.
  const Association b =
      associate(stamped({0, 100'000'000}, "ref"),
                stamped({-2'000'000, 1'000'000, 4'000'000, 99'000'000, 130'000'000}, "est"));
  EXPECT_EQ(b.est_index, (std::vector<std::size_t>{1, 3}));
}

TEST(Associate, EquallyLongTrajectoriesWalkTheEstimate) {
  // evo walks the reference only when the estimate is strictly longer. With equal lengths every
  // estimate pose looks for its nearest reference pose: the one at 5 ms pairs with the reference
  // at 0 (matched twice) and the reference at 1 s stays unmatched. Walking the reference instead
  // drops the estimate at 5 ms: 3 pairs instead of 4.
  const PoseTrajectory ref = stamped({0, 1'000'000'000, 2'000'000'000, 3'000'000'000}, "ref");
  const PoseTrajectory est = stamped({0, 5'000'000, 2'000'000'000, 3'000'000'000}, "est");
  const Association a = associate(ref, est, {0.01, 0.0});
  EXPECT_EQ(a.ref_index, (std::vector<std::size_t>{0, 0, 2, 3}));
  EXPECT_EQ(a.est_index, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(a.est.t_ns[1], 5'000'000);
}

TEST(Associate, MaxDiffBeyondTheNanosecondRangeAcceptsAnyDifference) {
  const PoseTrajectory ref = stamped({0, 1'000'000'000, 2'000'000'000}, "ref");
  const PoseTrajectory est = stamped({400'000'000'000}, "est");  // 398 s after the last one
  for (const double max_diff : {std::numeric_limits<double>::infinity(), 1e10, 9.3e9, 9e9}) {
    const Association a = associate(ref, est, {max_diff, 0.0});
    EXPECT_EQ(a.ref_index, (std::vector<std::size_t>{2})) << max_diff;
    EXPECT_EQ(a.est_index, (std::vector<std::size_t>{0})) << max_diff;
  }
  // Stamps 1.8e19 ns apart: the difference does not fit in int64 and must not wrap to a small one.
  const PoseTrajectory early = stamped({-9'000'000'000'000'000'000}, "early");
  const PoseTrajectory late = stamped({9'000'000'000'000'000'000}, "late");
  EXPECT_THROW(associate(early, late, {1.0, 0.0}), InputError);
  EXPECT_EQ(associate(early, late, {std::numeric_limits<double>::infinity(), 0.0}).ref.size(), 1u);
}

TEST(Associate, RejectsOffsetsOutsideTheNanosecondRange) {
  const PoseTrajectory ref = stamped({0, 1'000'000'000}, "ref");
  const PoseTrajectory est = stamped({0, 1'000'000'000}, "est");
  for (const double bad :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::quiet_NaN(), 1e10, -9.3e9}) {
    EXPECT_THAT(
        [&] {
          associate(ref, est, {0.01, bad});
        },
        ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("time offset")))
        << bad;
  }
  // In range itself, but it moves an estimate stamp (1.4e18 ns) past the int64 range.
  const PoseTrajectory late = stamped({1'400'000'000'000'000'000}, "late");
  EXPECT_THAT(
      [&] {
        associate(late, late, {0.01, 8e9});
      },
      ::testing::ThrowsMessage<InputError>(
          ::testing::HasSubstr("moves stamp 1400000000.000000000 s of 'late'")));
  // A large offset that keeps the stamps in range is accepted.
  EXPECT_EQ(associate(late, late, {std::numeric_limits<double>::infinity(), -8e9}).ref.size(), 1u);
}

TEST(Associate, RejectsStampsThatDoNotIncrease) {
  EXPECT_THAT(
      [] {
        associate(stamped({0, 10}, "ref"), stamped({5, 5}, "est"));
      },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("do not increase at pose 1")));
}

TEST(Associate, ByIndexWithoutStamps) {
  PoseTrajectory ref = test::straight_line(5);
  PoseTrajectory est = test::straight_line(5);
  ref.t_ns.clear();
  est.t_ns.clear();
  const Association a = associate(ref, est);
  EXPECT_EQ(a.ref_index, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_FALSE(a.ref.has_stamps());

  PoseTrajectory shorter = test::straight_line(4);
  shorter.t_ns.clear();
  EXPECT_THAT([&] { associate(ref, shorter); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("has 5 poses")));
  // One stamped, one not: the KITTI file needs its times file.
  EXPECT_THAT([&] { associate(ref, test::straight_line(5)); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("times file")));
}

}  // namespace
}  // namespace lpvimo

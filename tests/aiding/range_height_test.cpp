#include "lpvimo/aiding/range_height.hpp"

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "cost_check.hpp"
#include "lpvimo/aiding/ground_level_tracker.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/world.hpp"

namespace lpvimo {
namespace {

const SE3 kTbr(rotation_from_rpy(0.05, 0.02, 0.0), Eigen::Vector3d(0.03, 0.01, -0.04));

void to_block(const SE3& T, double* x) {
  const Eigen::Quaterniond& q = T.quaternion();
  const Eigen::Vector3d& p = T.translation();
  const double tmp[7] = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
  std::copy(tmp, tmp + 7, x);
}

TEST(RangeHeight, InnovationVanishesForATrueTiltedReading) {
  World world;
  world.materials.emplace_back();
  world.finalize();
  const RangeBeam beam = RangeBeam::from(kTbr, Eigen::Vector3d(0, 0, -2));  // normalised
  EXPECT_NEAR(beam.u_b.norm(), 1.0, 1e-12);
  const SE3 T_w_b(rotation_from_rpy(0.3, -0.2, 1.1), Eigen::Vector3d(1, 2, 0.9));
  const Eigen::Vector3d origin = T_w_b * beam.p_b_r, dir = T_w_b.rotation() * beam.u_b;
  RayHit hit;
  ASSERT_TRUE(world.cast(origin, dir, 10.0, 0.0, hit));
  EXPECT_NEAR(range_height_innovation(beam, T_w_b.translation(), T_w_b.rotation(), hit.t, 0.0), 0.0,
              1e-9);
  // The state 5 cm too high shows as +5 cm.
  EXPECT_NEAR(range_height_innovation(beam, T_w_b.translation() + Eigen::Vector3d(0, 0, 0.05),
                                      T_w_b.rotation(), hit.t, 0.0),
              0.05, 1e-9);
  EXPECT_NEAR(beam_cos_to_down(beam, T_w_b.rotation()), -dir.z(), 1e-12);
}

TEST(RangeHeight, FactorJacobianMatchesNumericDifferentiation) {
  const RangeBeam beam = RangeBeam::from(kTbr, Eigen::Vector3d(0.1, 0, -1));
  const PoseManifold pm;
  const auto cost = make_range_height_factor(beam, 1.3, 0.2, 0.02);
  for (const Eigen::Vector3d& rpy :
       {Eigen::Vector3d(0.3, -0.2, 1.1), Eigen::Vector3d(-0.5, 0.4, -2)}) {
    double x[7];
    to_block(SE3(rotation_from_rpy(rpy.x(), rpy.y(), rpy.z()), Eigen::Vector3d(1, 2, 1.4)), x);
    test::expect_jacobians_match(*cost, {x}, {&pm}, 1e-6);
  }
  EXPECT_THROW(make_range_height_factor(beam, 1.0, 0.0, 0.0), InputError);
  // With the ground height as a parameter: the same residual, ∂r/∂g = −1/σ.
  const auto level_cost = make_range_height_level_factor(beam, 1.3, 0.02);
  double x[7], g[1] = {0.2};
  to_block(SE3(rotation_from_rpy(0.3, -0.2, 1.1), Eigen::Vector3d(1, 2, 1.4)), x);
  test::expect_jacobians_match(*level_cost, {x, g}, {&pm, nullptr}, 1e-6);
  double r_fixed = 0.0, r_level = 0.0;
  const double* fixed_blocks[] = {x};
  const double* level_blocks[] = {x, g};
  cost->Evaluate(fixed_blocks, &r_fixed, nullptr);
  level_cost->Evaluate(level_blocks, &r_level, nullptr);
  EXPECT_NEAR(r_level, r_fixed, 1e-12);
  EXPECT_THROW(make_range_height_level_factor(beam, 1.0, 0.0), InputError);
  EXPECT_THROW(RangeBeam::from(kTbr, Eigen::Vector3d::Zero()), InputError);
}

// Flying at a constant 1 m over a 15 cm kerb (x ∈ [5, 8] m) while the state's height drifts by
// 1 cm/s: the tracker re-anchors twice (up, then down), keeps the ground height within a couple
// of centimetres of the truth, and discards a single spurious reading instead of re-anchoring.
TEST(GroundLevelTracker, ReanchorsOnAKerbAndIgnoresASpike) {
  World world;
  world.materials.emplace_back();
  Primitive kerb;
  kerb.center = Eigen::Vector3d(6.5, 0, 0.075);
  kerb.half_extent = Eigen::Vector3d(1.5, 5, 0.075);
  world.primitives.push_back(kerb);
  world.finalize(1.0);
  const RangeBeam beam = RangeBeam::from(kTbr, Eigen::Vector3d(0, 0, -1));
  GroundLevelTracker tracker(GroundLevelConfig{}, 0.0);
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double rate_hz = 25.0, speed_mps = 1.0;
  int reanchored = 0, held_over_kerb_edges = 0;
  double max_ground_error = 0.0;
  for (int i = 0; i < 12 * 25; ++i) {
    const double t = i / rate_hz;
    const SE3 T_true(rotation_from_rpy(0.03 * std::sin(t), 0.02, 0.0),
                     Eigen::Vector3d(speed_mps * t, 0, 1.0));
    RayHit hit;
    ASSERT_TRUE(world.cast(T_true * beam.p_b_r, T_true.rotation() * beam.u_b, 5.0, t, hit));
    double range = hit.t + noise(rng);
    if (i == 100) range -= 0.3;  // one spurious reading (an insect, a hand)
    const Eigen::Vector3d p_est = T_true.translation() + Eigen::Vector3d(0, 0, 0.01 * t);
    const double e =
        range_height_innovation(beam, p_est, T_true.rotation(), range, tracker.ground_z());
    const auto decision = tracker.update(e);
    if (decision == GroundLevelTracker::Decision::kReanchored) ++reanchored;
    const double x = T_true.translation().x();
    const double true_ground = (x > 5.0 && x < 8.0) ? 0.15 : 0.0;
    if (decision == GroundLevelTracker::Decision::kHold &&
        (std::abs(x - 5) < 0.3 || std::abs(x - 8) < 0.3)) {
      ++held_over_kerb_edges;
    }
    // Away from the edges (where a decision is pending) the anchored ground follows the kerb,
    // up to the state's drift which the tracker rightly leaves to the height factor.
    if (std::abs(x - 5.0) > 0.3 && std::abs(x - 8.0) > 0.3) {
      max_ground_error = std::max(max_ground_error, std::abs(tracker.ground_z() - true_ground));
    }
  }
  const GroundLevelCounts& c = tracker.counts();
  EXPECT_EQ(reanchored, 2);
  EXPECT_EQ(c.reanchors, 2u);
  EXPECT_LT(max_ground_error, 0.04);
  EXPECT_GE(c.discarded, 1u);          // the spike
  EXPECT_EQ(held_over_kerb_edges, 6);  // persist_count − 1 per edge
  EXPECT_EQ(c.fused + c.held, 300u);
  std::printf(
      "ground tracker: fused %zu held %zu discarded %zu reanchors %zu, last step %.3f m, "
      "max ground error %.3f m\n",
      c.fused, c.held, c.discarded, c.reanchors, tracker.last_step_m(), max_ground_error);
}

// Up a 3 m ramp rising 0.3 m while the height is held by another sensor (the state follows the
// truth): without `max_mean_offset_m` the innovation's mean reaches the ramp's height (the height
// factor would pull the state up); with 0.1 m the ground is re-anchored as it rises.
TEST(GroundLevelTracker, RampNeedsTheMeanOffsetReanchor) {
  const auto ramp_ground = [](double x) { return std::clamp(0.1 * (x - 2.0), 0.0, 0.3); };
  for (double max_offset : {0.0, 0.1}) {
    GroundLevelConfig cfg;
    cfg.max_mean_offset_m = max_offset;
    GroundLevelTracker tracker(cfg, 0.0);
    double max_abs_e = 0.0;
    for (int i = 0; i < 8 * 25; ++i) {
      const double x = i / 25.0;  // 1 m/s
      // Level body 1 m above z = 0, straight-down beam: e = ground under the beam − ground_z.
      const double e = ramp_ground(x) - tracker.ground_z();
      max_abs_e = std::max(max_abs_e, std::abs(e));
      tracker.update(e);
    }
    const double final_error = std::abs(tracker.ground_z() - 0.3);
    std::printf(
        "ramp, max_mean_offset_m %.1f: reanchors %zu, max |e| %.3f m, final ground error "
        "%.3f m\n",
        max_offset, tracker.counts().reanchors, max_abs_e, final_error);
    if (max_offset == 0.0) {
      EXPECT_EQ(tracker.counts().reanchors, 0u);
      EXPECT_GT(max_abs_e, 0.29);
    } else {
      EXPECT_GE(tracker.counts().reanchors, 2u);
      EXPECT_LT(max_abs_e, 0.13);
      EXPECT_LT(final_error, 0.1);
    }
    EXPECT_EQ(tracker.counts().held, 0u);
  }
}

// Over a 0.3 m hump (up 3 m, flat 3 m, down 3 m) and back onto the floor while the state's
// height is 2 cm too high on the hump (another sensor holds it, imperfectly): every ramp
// re-anchor takes the mean offset, state error included, into the ground, and the last part of
// the way down (below max_mean_offset_m) is never re-anchored. Without the level memory the
// floor is re-found 0.1 m off; with it the ground returns exactly to the remembered floor.
TEST(GroundLevelTracker, LevelMemoryReturnsToTheFloorAfterAHump) {
  const auto hump = [](double x) {
    return std::clamp(0.1 * (x - 5.0), 0.0, 0.3) - std::clamp(0.1 * (x - 11.0), 0.0, 0.3);
  };
  const auto state_error = [](double x) { return (x > 5.0 && x < 14.0) ? 0.02 : 0.0; };
  for (double snap : {0.0, 0.04}) {
    GroundLevelConfig cfg;
    cfg.max_mean_offset_m = 0.1;
    cfg.level_snap_m = snap;
    GroundLevelTracker tracker(cfg, 0.0);
    double e = 0.0;
    for (int i = 0; i < 20 * 25; ++i) {
      const double x = i / 25.0;  // 1 m/s; floor again from x = 14 m
      e = hump(x) + state_error(x) - tracker.ground_z();
      tracker.update(e);
    }
    std::printf("hump, level_snap_m %.2f: reanchors %zu, final ground %.4f m, innovation %.4f m\n",
                snap, tracker.counts().reanchors, tracker.ground_z(), e);
    EXPECT_GE(tracker.counts().reanchors, 4u);
    if (snap == 0.0) {
      EXPECT_GT(std::abs(tracker.ground_z()), 0.005);
    } else {
      EXPECT_EQ(tracker.ground_z(), 0.0);  // exactly the remembered floor
      EXPECT_NEAR(e, 0.0, 1e-12);          // back on the floor the state is right again
    }
  }
}

// A kerb that is a new level stays one, a level seen only in passing is not remembered, and a
// return close to the remembered floor lands on it.
TEST(GroundLevelTracker, LevelMemoryKeepsNewLevels) {
  GroundLevelConfig cfg;
  cfg.level_snap_m = 0.04;
  GroundLevelTracker tracker(cfg, 0.0);
  for (int i = 0; i < 150; ++i) tracker.update(0.0);  // the floor, remembered after 100
  EXPECT_EQ(tracker.level_id(), 0);
  for (int i = 0; i < 50; ++i) tracker.update(0.12 - tracker.ground_z());  // kerb
  EXPECT_NEAR(tracker.ground_z(), 0.12, 1e-12);
  EXPECT_EQ(tracker.level_id(), 1);
  // A step 11 cm up after 50 readings on the kerb: the kerb is not remembered (50 < 100).
  for (int i = 0; i < 50; ++i) tracker.update(0.23 - tracker.ground_z());
  EXPECT_NEAR(tracker.ground_z(), 0.23, 1e-12);
  EXPECT_EQ(tracker.level_id(), 2);
  // Down to 0.14, 2 cm from the kerb seen in passing: a new level, not the kerb's.
  for (int i = 0; i < 50; ++i) tracker.update(0.14 - tracker.ground_z());
  EXPECT_NEAR(tracker.ground_z(), 0.14, 1e-12);
  EXPECT_EQ(tracker.level_id(), 3);
  // Down to 0.02, within 4 cm of the remembered floor: it lands on the floor, and its id.
  for (int i = 0; i < 50; ++i) tracker.update(0.02 - tracker.ground_z());
  EXPECT_EQ(tracker.ground_z(), 0.0);
  EXPECT_EQ(tracker.level_id(), 0);
  EXPECT_EQ(tracker.counts().reanchors, 4u);
}

// Two remembered levels 5 cm apart and the readings between them, within the snap of both but
// nearer the current one, or at the midpoint: the ground stays, and it is no re-anchor. (It was
// counted as one at every reading, snapping back onto the current level, or flipping between
// the two at the midpoint.) Within half a snap of the other level the ground moves there.
TEST(GroundLevelTracker, ReadingsBetweenTwoKnownLevelsStayOnTheNearerOne) {
  GroundLevelConfig cfg;
  cfg.max_mean_offset_m = 0.05;
  cfg.level_snap_m = 0.04;
  GroundLevelTracker tracker(cfg, 0.0);
  const auto feed = [&](double seen_z, int n) {
    for (int i = 0; i < n; ++i) tracker.update(seen_z - tracker.ground_z());
  };
  feed(0.0, 120);                                       // the floor, remembered
  for (int i = 1; i <= 200; ++i) feed(-0.0005 * i, 1);  // a slow ramp down to −0.1 m ...
  ASSERT_EQ(tracker.counts().reanchors, 1u);            // ... re-anchored once (offset 5 cm)
  const double lower = tracker.ground_z();
  ASSERT_NEAR(lower, -0.05, 0.005);
  feed(lower, 120);  // the lower level, remembered
  feed(-0.018, 60);  // back up, nearer the floor: lands on it (the one re-anchor expected)
  EXPECT_EQ(tracker.ground_z(), 0.0);
  EXPECT_EQ(tracker.counts().reanchors, 2u);
  // 1.8 cm from the floor, 3.2 cm from the lower level: within the snap of both.
  feed(-0.018, 200);
  EXPECT_EQ(tracker.ground_z(), 0.0);
  EXPECT_EQ(tracker.counts().reanchors, 2u);
  // Hovering at the midpoint (2.5 ± 0.3 cm from each) flips nothing: a dead band between them.
  for (int i = 0; i < 400; ++i) feed(i % 2 ? -0.022 : -0.028, 1);
  EXPECT_EQ(tracker.ground_z(), 0.0);
  EXPECT_EQ(tracker.counts().reanchors, 2u);
  feed(lower + 0.01, 60);  // within half a snap of the lower level: back on it
  EXPECT_EQ(tracker.ground_z(), lower);
  EXPECT_EQ(tracker.counts().reanchors, 3u);
}

// Without a given ground the first reading anchors it: a vehicle starting 0.9 m above its floor
// (ground at z = −0.9 in a world whose origin is the first pose). With max_mean_offset_m = 0
// (no other height sensor) a ground guessed at 0 would have stayed there and every fused reading
// would have pulled the state 0.9 m up.
TEST(GroundLevelTracker, FirstReadingAnchorsAnUnknownGround) {
  GroundLevelConfig cfg;
  cfg.max_mean_offset_m = 0.0;
  GroundLevelTracker tracker(cfg);
  const double floor_z = -0.9;
  EXPECT_EQ(tracker.update(floor_z - tracker.ground_z()), GroundLevelTracker::Decision::kFuse);
  EXPECT_NEAR(tracker.ground_z(), floor_z, 1e-12);
  EXPECT_EQ(tracker.level_id(), 0);
  EXPECT_EQ(tracker.counts().reanchors, 0u);  // the initial level, not a change of level
  // The state's height 1 cm off: a reading's innovation against the anchored ground, fused.
  EXPECT_EQ(tracker.update(floor_z + 0.01 - tracker.ground_z()),
            GroundLevelTracker::Decision::kFuse);
  EXPECT_NEAR(tracker.ground_z(), floor_z, 1e-12);
  // A given ground is kept: the same first reading is a 0.9 m offset, fused as the state's.
  GroundLevelTracker given(cfg, 0.0);
  EXPECT_EQ(given.update(floor_z), GroundLevelTracker::Decision::kFuse);
  EXPECT_EQ(given.ground_z(), 0.0);
}

// A state whose height runs away from the ground (5 cm per reading: no two innovations agree
// within consistency_m) gives candidates that never make a step. Held without end, the height
// factors would never come back; after max_held_readings the next reading is fused.
TEST(GroundLevelTracker, CandidatesThatNeverAgreeAreFusedAfterALongHold) {
  GroundLevelConfig cfg;
  cfg.max_held_readings = 25;
  GroundLevelTracker tracker(cfg, 0.0);
  for (int i = 0; i < 20; ++i) tracker.update(0.0);
  int fused = 0;
  for (int k = 1; k <= 100; ++k) {
    if (tracker.update(0.05 * k) == GroundLevelTracker::Decision::kFuse) ++fused;
  }
  EXPECT_EQ(tracker.counts().reanchors, 0u);
  // Reading 1 is within jump_threshold_m of the mean and fused; 2–26 held, 27 fused, and so on.
  EXPECT_EQ(tracker.counts().forced, 3u);  // readings 27, 53, 79
  EXPECT_EQ(fused, 4);
  EXPECT_EQ(tracker.ground_z(), 0.0);
  // A real step still re-anchors after persist_count agreeing readings.
  GroundLevelTracker step(cfg, 0.0);
  for (int i = 0; i < 20; ++i) step.update(0.0);
  for (int i = 0; i < 4; ++i) step.update(0.15);
  EXPECT_EQ(step.counts().reanchors, 1u);
  EXPECT_EQ(step.counts().forced, 0u);
}

}  // namespace
}  // namespace lpvimo

// Detects a change of ground level under a range sensor (step, kerb, ramp end) and re-anchors
// the ground height instead of letting the height factor pull the state (docs/factors.md §7.2).
// Input: the innovation e = (beam end z) − ground_z of each reading at the current state
// (range_height_innovation). The state's own height drifts slowly, so e follows a smooth mean m
// (exponential average of fused readings). A reading with |e − m| > jump_threshold_m is held
// (not fused) as a candidate; persist_count consecutive candidates that agree within
// consistency_m mean the ground moved: ground_z += median(candidates) − m. Candidates that do not
// persist were outliers and are discarded. Every reading is counted.
// A ramp changes e gradually, so the mean follows it and no step is seen. Where another sensor
// holds the height (LiDAR), `max_mean_offset_m` > 0 also re-anchors when |m| exceeds it (the
// offset is then the ground's, not the state's). With the range as the only height reference
// (imu_flow) leave it 0: the ground is then assumed flat between steps.
// Level memory: every re-anchor carries the state's own height error at that moment into
// ground_z, so a vehicle that leaves a floor and comes back (ramp hump, kerb, box) would return to
// a level that is off by the sum of those errors. A level the tracker has stayed on for
// `level_memory_readings` fused readings is remembered; a re-anchor that lands within
// `level_snap_m` of a remembered level takes that level, and the difference goes to the mean m
// (it is the state's error, not the ground's). The initial level is remembered like any other.
// Initial ground: given, or (the Estimator) where the first reading puts it, since a vehicle may
// start at any height above its ground.
// With max_mean_offset_m > 0 a mean that puts the ground within level_snap_m of another
// remembered level also re-anchors there: a ramp back onto a known floor ends with an offset
// below max_mean_offset_m that would otherwise stay with the height factor.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

namespace lpvimo {

class ConfigReader;

struct GroundLevelConfig {
  double jump_threshold_m = 0.08;  ///< |e − m| above which a reading is a step candidate [m]
  double consistency_m = 0.04;     ///< candidates must agree with the first within this [m]
  int persist_count = 4;           ///< consecutive agreeing candidates to re-anchor
  double mean_alpha = 0.2;         ///< weight of a new fused reading in the mean m (0, 1]
  double max_mean_offset_m = 0.0;  ///< > 0: re-anchor when |m| exceeds it (ramps) [m]; 0 = off
  /// A re-anchor this close to a remembered level takes that level [m]; 0 = off.
  double level_snap_m = 0.04;
  int level_memory_readings = 100;  ///< fused readings on a level before it is remembered
  /// Held readings in a row after which the next one is fused as the state's error: a run of
  /// candidates that never agree is no step, and the state must not go without a height.
  int max_held_readings = 25;
  /// Reads the keys above (optional); ConfigError for values out of range.
  static GroundLevelConfig load(const ConfigReader& section);
};

struct GroundLevelCounts {
  std::size_t fused = 0;      ///< readings to fuse (including those that triggered a re-anchor)
  std::size_t held = 0;       ///< readings held as candidates
  std::size_t discarded = 0;  ///< held readings that did not persist (outliers)
  std::size_t reanchors = 0;  ///< ground-level changes detected
  std::size_t forced = 0;     ///< fused after max_held_readings held ones (no step found)
};

class GroundLevelTracker {
 public:
  enum class Decision {
    kFuse,        ///< fuse the reading against ground_z()
    kHold,        ///< do not fuse (a possible step; decided by the next readings)
    kReanchored,  ///< ground_z() just moved; fuse this reading against the new value
  };

  /// Ground at world z = `ground_z` [m] from the start.
  GroundLevelTracker(const GroundLevelConfig& config, double ground_z);
  /// Ground unknown until the first reading: update() anchors it where that reading puts it
  /// (ground_z += e, the state's height taken as right at that moment), then fuses it.
  explicit GroundLevelTracker(const GroundLevelConfig& config);

  /// Feeds the innovation e [m] of one reading computed with the current ground_z().
  /// `may_reanchor` = false (the caller knows the state's height is not trustworthy, e.g. an
  /// accelerometer fault, or the vehicle stands on the ground it measures): a jump is the
  /// state's own error, so the reading is fused and any candidates are discarded.
  Decision update(double innovation_m, bool may_reanchor = true);

  /// World z of the ground under the sensor [m].
  double ground_z() const { return ground_z_; }
  /// Identity of the current level: 0 for the initial one, a new number for every re-anchor
  /// onto a level not remembered, the remembered level's number when it snaps back onto one
  /// (so readings on the same floor before and after a ramp share it; backend/pose_graph.hpp).
  int level_id() const { return level_id_; }
  /// Last change of ground level applied [m] (0 before the first).
  double last_step_m() const { return last_step_m_; }
  const GroundLevelCounts& counts() const { return counts_; }

 private:
  GroundLevelConfig config_;
  /// Moves the ground to `z` (a re-anchor), or to a remembered level within level_snap_m.
  void move_ground_to(double z);
  /// Index (into known_levels_) of the remembered level nearest to z within `radius_m`.
  std::optional<std::size_t> known_level_near(double z, double radius_m) const;

  double ground_z_, mean_ = 0.0, last_step_m_ = 0.0;
  bool has_mean_ = false;
  bool anchored_ = true;  ///< false until the first reading when no initial ground was given
  std::vector<double> known_levels_;  ///< remembered ground levels [m]
  std::vector<int> known_level_ids_;  ///< their level_id()
  int level_id_ = 0, next_level_id_ = 1;
  int readings_on_level_ = 0;  ///< fused readings since the last re-anchor
  int held_in_a_row_ = 0;      ///< readings held since the last fused one
  std::vector<double> candidates_;
  GroundLevelCounts counts_;
};

}  // namespace lpvimo

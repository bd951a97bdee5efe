#include "lpvimo/aiding/ground_level_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "lpvimo/io/config_reader.hpp"
#include "positive_key.hpp"

namespace lpvimo {

GroundLevelConfig GroundLevelConfig::load(const ConfigReader& s) {
  GroundLevelConfig c;
  read_positive(s, "jump_threshold_m", c.jump_threshold_m);
  read_positive(s, "consistency_m", c.consistency_m);
  read_positive(s, "persist_count", c.persist_count);
  read_positive(s, "mean_alpha", c.mean_alpha);
  if (c.mean_alpha > 1.0) throw ConfigError(s.where("mean_alpha") + ": must be ≤ 1");
  read_non_negative(s, "max_mean_offset_m", c.max_mean_offset_m);
  read_non_negative(s, "level_snap_m", c.level_snap_m);
  read_positive(s, "level_memory_readings", c.level_memory_readings);
  read_positive(s, "max_held_readings", c.max_held_readings);
  return c;
}

GroundLevelTracker::GroundLevelTracker(const GroundLevelConfig& config, double ground_z)
    : config_(config), ground_z_(ground_z) {}

GroundLevelTracker::GroundLevelTracker(const GroundLevelConfig& config)
    : config_(config), ground_z_(0.0), anchored_(false) {}

std::optional<std::size_t> GroundLevelTracker::known_level_near(double z, double radius_m) const {
  std::optional<std::size_t> nearest;
  double nearest_m = radius_m;
  for (std::size_t i = 0; i < known_levels_.size(); ++i) {
    if (std::abs(z - known_levels_[i]) <= nearest_m) {
      nearest_m = std::abs(z - known_levels_[i]);
      nearest = i;
    }
  }
  return nearest;
}

void GroundLevelTracker::move_ground_to(double z) {
  const std::optional<std::size_t> known = known_level_near(z, config_.level_snap_m);
  const double snapped = known ? known_levels_[*known] : z;
  level_id_ = known ? known_level_ids_[*known] : next_level_id_++;
  // The innovation against the new ground grows by what the snap moved: that part is the
  // state's own height error.
  mean_ += z - snapped;
  last_step_m_ = snapped - ground_z_;
  ground_z_ = snapped;
  readings_on_level_ = 0;
  ++counts_.reanchors;
}

GroundLevelTracker::Decision GroundLevelTracker::update(double e, bool may_reanchor) {
  if (!anchored_) {
    // The first reading says where the ground is; against it the innovation is 0.
    ground_z_ += e;
    e = 0.0;
    anchored_ = true;
  }
  if (!has_mean_) {
    mean_ = e;
    has_mean_ = true;
  }
  // Candidates that have not agreed for max_held_readings are no step (the state's own height
  // runs away from the ground meanwhile): fuse, as when no re-anchor is allowed.
  const bool held_too_long = held_in_a_row_ >= config_.max_held_readings;
  if (!may_reanchor || held_too_long || std::abs(e - mean_) <= config_.jump_threshold_m) {
    if (held_too_long) ++counts_.forced;
    held_in_a_row_ = 0;
    counts_.discarded += candidates_.size();
    candidates_.clear();
    mean_ += config_.mean_alpha * (e - mean_);
    ++counts_.fused;
    // Where the readings put the ground. With another sensor holding the height, a slow change
    // of ground level (ramp) moves the ground, not the state: once the mean offset exceeds
    // max_mean_offset_m, or once it reaches another remembered level (the end of a ramp back
    // onto a known floor leaves an offset below the threshold).
    const double seen_z = ground_z_ + mean_;
    // The readings put the ground within half the snap of another remembered level. Levels are
    // more than a snap apart, so that level is the nearest, and between two levels less than
    // two snaps apart a dead band is left: with any level within the snap, readings between
    // two such levels re-anchored at every reading (onto the nearer one, often the current),
    // and hovering at the midpoint flipped between them (scene d, seed 5: 1290 changes).
    const auto back_on_known_level = [&] {
      const std::optional<std::size_t> near = known_level_near(seen_z, 0.5 * config_.level_snap_m);
      return near && std::abs(known_levels_[*near] - ground_z_) > config_.level_snap_m;
    };
    if (config_.max_mean_offset_m > 0.0 &&
        (std::abs(mean_) > config_.max_mean_offset_m || back_on_known_level())) {
      mean_ = 0.0;
      move_ground_to(seen_z);
      return Decision::kReanchored;
    }
    if (++readings_on_level_ == config_.level_memory_readings &&
        !known_level_near(ground_z_, config_.level_snap_m)) {
      known_levels_.push_back(ground_z_);
      known_level_ids_.push_back(level_id_);
    }
    return Decision::kFuse;
  }
  if (!candidates_.empty() && std::abs(e - candidates_.front()) > config_.consistency_m) {
    counts_.discarded += candidates_.size();
    candidates_.clear();
  }
  candidates_.push_back(e);
  if (static_cast<int>(candidates_.size()) < config_.persist_count) {
    ++counts_.held;
    ++held_in_a_row_;
    return Decision::kHold;
  }
  held_in_a_row_ = 0;
  // The candidates before this one were held; this one is fused against the new level.
  std::vector<double> sorted = candidates_;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                   sorted.end());
  move_ground_to(ground_z_ + sorted[sorted.size() / 2] - mean_);
  candidates_.clear();
  ++counts_.fused;
  return Decision::kReanchored;
}

}  // namespace lpvimo

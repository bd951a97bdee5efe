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
  return c;
}

GroundLevelTracker::GroundLevelTracker(const GroundLevelConfig& config, double ground_z)
    : config_(config), ground_z_(ground_z) {}

GroundLevelTracker::Decision GroundLevelTracker::update(double e, bool may_reanchor) {
  if (!has_mean_) {
    mean_ = e;
    has_mean_ = true;
  }
  if (!may_reanchor || std::abs(e - mean_) <= config_.jump_threshold_m) {
    counts_.discarded += candidates_.size();
    candidates_.clear();
    mean_ += config_.mean_alpha * (e - mean_);
    ++counts_.fused;
    if (config_.max_mean_offset_m > 0.0 && std::abs(mean_) > config_.max_mean_offset_m) {
      // A slow change of ground level (ramp): move the ground, not the state.
      last_step_m_ = mean_;
      ground_z_ += mean_;
      mean_ = 0.0;
      ++counts_.reanchors;
      return Decision::kReanchored;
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
    return Decision::kHold;
  }
  // The candidates before this one were held; this one is fused against the new level.
  std::vector<double> sorted = candidates_;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                   sorted.end());
  last_step_m_ = sorted[sorted.size() / 2] - mean_;
  ground_z_ += last_step_m_;
  candidates_.clear();
  ++counts_.reanchors;
  ++counts_.fused;
  return Decision::kReanchored;
}

}  // namespace lpvimo

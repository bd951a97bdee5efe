// Whether a configured sensor frame period fits the readings (docs/factors.md §6.5).
//
// The dropped-frame rescaling takes every gap of n ≥ 2 periods for n − 1 missed frames. A
// sensor that runs at its frame period delivers some readings one period apart, however many it
// drops; one whose readings never come closer than 1.5 periods over a run of them does not run at
// that period (a preset written for another sensor), and with it every reading would be taken to
// follow dropped frames and scaled down. The check disproves the period on such evidence; it
// never adjusts it.
#pragma once

#include <limits>

namespace lpvimo {

class FramePeriodCheck {
 public:
  /// `frame_period_s` > 0; the verdict is taken after `gaps` reading gaps.
  explicit FramePeriodCheck(double frame_period_s, int gaps = 50);
  /// Feeds the gap [s] between two consecutive readings. True from the gap on which the period is
  /// disproved (no gap below 1.5 periods among the first `gaps`), and ever after.
  bool add_gap(double gap_s);
  bool disproved() const { return disproved_; }
  double min_gap_s() const { return min_gap_s_; }

 private:
  double frame_period_s_;
  int gaps_needed_;
  int gaps_seen_ = 0;
  double min_gap_s_ = std::numeric_limits<double>::infinity();
  bool disproved_ = false;
};

}  // namespace lpvimo

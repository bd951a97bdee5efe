#include "lpvimo/aiding/frame_period_check.hpp"

#include <algorithm>
#include <cmath>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

FramePeriodCheck::FramePeriodCheck(double frame_period_s, int gaps)
    : frame_period_s_(frame_period_s), gaps_needed_(gaps) {
  if (!(frame_period_s > 0.0) || !std::isfinite(frame_period_s) || gaps < 1) {
    throw InputError("FramePeriodCheck: frame period must be > 0 and gaps >= 1");
  }
}

bool FramePeriodCheck::add_gap(double gap_s) {
  if (disproved_ || gaps_seen_ >= gaps_needed_) return disproved_;
  if (std::isfinite(gap_s) && gap_s > 0.0) {
    min_gap_s_ = std::min(min_gap_s_, gap_s);
    ++gaps_seen_;
  }
  // A sensor at this period delivers some readings one period apart (single frames).
  if (gaps_seen_ == gaps_needed_) disproved_ = min_gap_s_ > 1.5 * frame_period_s_;
  return disproved_;
}

}  // namespace lpvimo

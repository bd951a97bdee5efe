#include "lpvimo/aiding/range_at_stamp.hpp"

#include <algorithm>
#include <iterator>

namespace lpvimo {

std::optional<double> range_at_stamp(const std::deque<RangeSample>& readings, TimeNs t_ns,
                                     double max_gap_s) {
  const TimeNs max_gap = s_to_ns(max_gap_s);
  const auto after = std::lower_bound(readings.begin(), readings.end(), t_ns,
                                      [](const RangeSample& r, TimeNs t) { return r.t_ns < t; });
  const RangeSample* b =
      after != readings.end() && after->t_ns - t_ns <= max_gap ? &*after : nullptr;
  const RangeSample* a = after != readings.begin() && t_ns - std::prev(after)->t_ns <= max_gap
                             ? &*std::prev(after)
                             : nullptr;
  if (a && b) {  // b->t_ns ≥ t_ns > a->t_ns
    const double w = static_cast<double>(t_ns - a->t_ns) / static_cast<double>(b->t_ns - a->t_ns);
    return a->range_m + w * (b->range_m - a->range_m);
  }
  if (a) return a->range_m;
  if (b) return b->range_m;
  return std::nullopt;
}

}  // namespace lpvimo

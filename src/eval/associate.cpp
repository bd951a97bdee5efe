// Timestamp / index association (see associate.hpp).
#include "lpvimo/eval/associate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/eval/report.hpp"
#include "lpvimo/io/trajectory_io.hpp"

namespace lpvimo {
namespace {

/// |a − b| in unsigned arithmetic: exact even when the difference does not fit in int64.
std::uint64_t abs_diff(TimeNs a, TimeNs b) {
  const auto ua = static_cast<std::uint64_t>(a);
  const auto ub = static_cast<std::uint64_t>(b);
  return a > b ? ua - ub : ub - ua;
}

/// Index of the stamp in `sorted` nearest to `t` (the earlier one on a tie, like numpy's argmin).
std::size_t nearest(const std::vector<TimeNs>& sorted, TimeNs t) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t);
  if (it == sorted.begin()) return 0;
  if (it == sorted.end()) return sorted.size() - 1;
  const std::size_t after = static_cast<std::size_t>(it - sorted.begin());
  return abs_diff(t, sorted[after - 1]) <= abs_diff(*it, t) ? after - 1 : after;
}

/// 2^63 ns in seconds: the first duration that int64 nanoseconds cannot hold.
constexpr double kInt64RangeS = 9.223372036854775808e9;

/// The largest accepted stamp difference [ns]; one at or beyond the int64 range accepts any.
std::uint64_t max_diff_ns(double max_diff_s) {
  if (!(max_diff_s >= 0.0)) {
    throw InputError("associate: max time difference must be >= 0 s, got " +
                     format_double(max_diff_s));
  }
  if (max_diff_s >= kInt64RangeS) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(s_to_ns(max_diff_s));
}

/// The estimate stamps plus the offset, InputError when the offset or a shifted stamp is outside
/// the int64 ns range.
std::vector<TimeNs> shifted_stamps(const PoseTrajectory& est, double offset_s) {
  if (!std::isfinite(offset_s) || !(std::abs(offset_s) < kInt64RangeS)) {
    throw InputError("associate: time offset " + format_double(offset_s) +
                     " s is not finite or beyond ±9.2e9 s (the int64 nanosecond range)");
  }
  const TimeNs offset_ns = s_to_ns(offset_s);
  std::vector<TimeNs> shifted(est.t_ns);
  for (TimeNs& t : shifted) {
    const bool overflow = offset_ns > 0 ? t > std::numeric_limits<TimeNs>::max() - offset_ns
                                        : t < std::numeric_limits<TimeNs>::min() - offset_ns;
    if (overflow) {
      throw InputError("associate: time offset " + format_double(offset_s) + " s moves stamp " +
                       format_ns_as_seconds(t) + " s of '" + est.name +
                       "' outside the int64 nanosecond range");
    }
    t += offset_ns;
  }
  return shifted;
}

void require_increasing(const PoseTrajectory& t) {
  if (t.t_ns.size() != t.size()) {
    throw InputError("associate: '" + t.name + "' has " + std::to_string(t.t_ns.size()) +
                     " stamps for " + std::to_string(t.size()) + " poses");
  }
  for (std::size_t i = 1; i < t.t_ns.size(); ++i) {
    if (t.t_ns[i] <= t.t_ns[i - 1]) {
      throw InputError("associate: stamps of '" + t.name + "' do not increase at pose " +
                       std::to_string(i) + " (" + format_ns_as_seconds(t.t_ns[i]) + " s)");
    }
  }
}

}  // namespace

Association associate(const PoseTrajectory& ref, const PoseTrajectory& est,
                      const AssociationOptions& options) {
  Association a;
  a.ref_total = ref.size();
  a.est_total = est.size();
  if (ref.empty() || est.empty()) {
    throw InputError("associate: '" + (ref.empty() ? ref.name : est.name) + "' has no poses");
  }
  if (ref.has_stamps() != est.has_stamps()) {
    throw InputError("associate: '" + (ref.has_stamps() ? est.name : ref.name) +
                     "' has no stamps but '" + (ref.has_stamps() ? ref.name : est.name) +
                     "' has; give the KITTI file its times file");
  }
  if (!ref.has_stamps()) {
    if (ref.size() != est.size()) {
      throw InputError("associate by index: '" + ref.name + "' has " + std::to_string(ref.size()) +
                       " poses, '" + est.name + "' " + std::to_string(est.size()));
    }
    for (std::size_t i = 0; i < ref.size(); ++i) {
      a.ref_index.push_back(i);
      a.est_index.push_back(i);
    }
  } else {
    const std::uint64_t max_diff = max_diff_ns(options.max_diff_s);
    require_increasing(ref);
    require_increasing(est);
    const std::vector<TimeNs> est_shifted = shifted_stamps(est, options.offset_s);
    // evo walks the reference only when the estimate is longer (snd_longer), else the estimate.
    const bool walk_ref = est.size() > ref.size();
    const std::vector<TimeNs>& walk = walk_ref ? ref.t_ns : est_shifted;
    const std::vector<TimeNs>& search = walk_ref ? est_shifted : ref.t_ns;
    for (std::size_t i = 0; i < walk.size(); ++i) {
      const std::size_t j = nearest(search, walk[i]);
      if (abs_diff(walk[i], search[j]) > max_diff) continue;
      a.ref_index.push_back(walk_ref ? i : j);
      a.est_index.push_back(walk_ref ? j : i);
    }
    if (a.ref_index.empty()) {
      throw InputError(
          "associate: no stamps of '" + est.name + "' (offset " + std::to_string(options.offset_s) +
          " s) within " + std::to_string(options.max_diff_s) + " s of '" + ref.name + "' (" +
          format_ns_as_seconds(ref.t_ns.front()) + " … " + format_ns_as_seconds(ref.t_ns.back()) +
          " s vs " + format_ns_as_seconds(est.t_ns.front()) + " … " +
          format_ns_as_seconds(est.t_ns.back()) + " s)");
    }
  }
  a.ref = ref.subset(a.ref_index);
  a.est = est.subset(a.est_index);
  return a;
}

}  // namespace lpvimo

// Timestamp / index association (see associate.hpp).
#include "lpvimo/eval/associate.hpp"

#include <algorithm>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/trajectory_io.hpp"

namespace lpvimo {
namespace {

/// Index of the stamp in `sorted` nearest to `t` (the earlier one on a tie, like numpy's argmin).
std::size_t nearest(const std::vector<TimeNs>& sorted, TimeNs t) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t);
  if (it == sorted.begin()) return 0;
  if (it == sorted.end()) return sorted.size() - 1;
  const std::size_t after = static_cast<std::size_t>(it - sorted.begin());
  return (t - sorted[after - 1] <= *it - t) ? after - 1 : after;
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
    if (!(options.max_diff_s >= 0.0)) {
      throw InputError("associate: max time difference must be >= 0 s");
    }
    require_increasing(ref);
    require_increasing(est);
    const TimeNs max_diff_ns = s_to_ns(options.max_diff_s);
    const TimeNs offset_ns = s_to_ns(options.offset_s);
    std::vector<TimeNs> est_shifted(est.t_ns);
    for (TimeNs& t : est_shifted) t += offset_ns;
    // evo walks the shorter trajectory (the reference when both are equally long).
    const bool est_shorter = est.size() < ref.size();
    const std::vector<TimeNs>& walk = est_shorter ? est_shifted : ref.t_ns;
    const std::vector<TimeNs>& search = est_shorter ? ref.t_ns : est_shifted;
    for (std::size_t i = 0; i < walk.size(); ++i) {
      const std::size_t j = nearest(search, walk[i]);
      const TimeNs diff = walk[i] > search[j] ? walk[i] - search[j] : search[j] - walk[i];
      if (diff > max_diff_ns) continue;
      a.ref_index.push_back(est_shorter ? j : i);
      a.est_index.push_back(est_shorter ? i : j);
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

// Relative pose error and evo's pair selection (see metrics.hpp).
#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/eval/metrics.hpp"
#include "lpvimo/eval/report.hpp"

namespace lpvimo {
namespace {

using IdPairs = std::vector<std::pair<std::size_t, std::size_t>>;

/// The first k in [lo, hi) for which pred(k) holds, hi if none; pred must be false, then true.
template <typename Pred>
std::size_t first_where(std::size_t lo, std::size_t hi, Pred pred) {
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (pred(mid)) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return lo;
}

IdPairs pairs_by_frames(std::size_t n, std::size_t d, bool all_pairs) {
  IdPairs pairs;
  if (all_pairs) {
    for (std::size_t i = 0; i + d < n; ++i) pairs.emplace_back(i, i + d);
  } else {
    for (std::size_t i = 0; i + d < n; i += d) pairs.emplace_back(i, i + d);
  }
  return pairs;
}

IdPairs pairs_by_path(const PoseTrajectory& traj, double delta_m, double tol_m, bool all_pairs) {
  IdPairs pairs;
  const std::size_t n = traj.size();
  if (!all_pairs) {
    // evo's filter_pairs_by_path: record i whenever the path since the last record reaches
    // delta; the first record is not index 0 but the first index that is delta from the start.
    std::vector<std::size_t> ids;
    double path_m = 0.0;
    for (std::size_t i = 1; i < n; ++i) {
      path_m += (traj.position(i) - traj.position(i - 1)).norm();
      if (path_m >= delta_m) {
        ids.push_back(i);
        path_m = 0.0;
      }
    }
    for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
    return pairs;
  }
  std::vector<double> dist(n, 0.0);  // path length from the first pose [m]
  for (std::size_t i = 1; i < n; ++i) {
    dist[i] = dist[i - 1] + (traj.position(i) - traj.position(i - 1)).norm();
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    // evo: the first j > i of least |(dist[j] − dist[i]) − delta| (np.argmin), in its arithmetic.
    // The signed excess never decreases with j (rounding is monotonic), so that j is the first
    // one with excess ≥ 0 or, when closer, the first of the run of equal excesses just below it
    // (the path stands still there); on a tie the lower index.
    const auto excess = [&](std::size_t j) { return (dist[j] - dist[i]) - delta_m; };
    const std::size_t above =
        first_where(i + 1, n, [&](std::size_t j) { return excess(j) >= 0.0; });
    std::size_t j = above;
    if (above > i + 1) {
      const double below_excess = excess(above - 1);
      const std::size_t below =
          first_where(i + 1, above, [&](std::size_t k) { return excess(k) >= below_excess; });
      if (above == n || -below_excess <= excess(above)) j = below;
    }
    if (std::abs(excess(j)) <= tol_m) pairs.emplace_back(i, j);
  }
  return pairs;
}

}  // namespace

RpeUnit parse_rpe_unit(std::string_view name) {
  if (name == "f" || name == "frames") return RpeUnit::kFrames;
  if (name == "m" || name == "meters" || name == "metres") return RpeUnit::kMeters;
  throw ConfigError("unknown RPE delta unit '" + std::string(name) + "' (expected f or m)");
}

RpePairsFrom parse_rpe_pairs(std::string_view name) {
  if (name == "estimate") return RpePairsFrom::kEstimate;
  if (name == "reference") return RpePairsFrom::kReference;
  throw ConfigError("unknown RPE pair source '" + std::string(name) +
                    "' (expected estimate or reference)");
}

std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const PoseTrajectory& trajectory,
                                                           const RpeOptions& options) {
  if (!(options.delta > 0.0)) {
    throw ConfigError("RPE delta must be positive, got " + message_number(options.delta));
  }
  IdPairs pairs;
  if (options.unit == RpeUnit::kFrames) {
    if (options.delta != std::floor(options.delta)) {
      throw ConfigError("RPE delta in frames must be an integer, got " +
                        std::to_string(options.delta));
    }
    // A delta of the length or more gives no pair (reported below); it may not fit in size_t.
    if (options.delta < static_cast<double>(trajectory.size())) {
      pairs = pairs_by_frames(trajectory.size(), static_cast<std::size_t>(options.delta),
                              options.all_pairs);
    }
  } else {
    pairs = pairs_by_path(trajectory, options.delta, options.delta * options.rel_tol,
                          options.all_pairs);
  }
  if (pairs.empty()) {
    throw InputError("RPE: delta " + format_double(options.delta) +
                     (options.unit == RpeUnit::kFrames ? " frames" : " m") +
                     " gives no pose pairs on '" + trajectory.name + "' (" +
                     std::to_string(trajectory.size()) + " poses, " +
                     std::to_string(trajectory.path_length_m()) + " m)");
  }
  return pairs;
}

RpeResult compute_rpe(const PoseTrajectory& ref, const PoseTrajectory& est,
                      const RpeOptions& options) {
  if (ref.size() != est.size() || ref.empty()) {
    throw InputError("RPE: '" + est.name + "' (" + std::to_string(est.size()) + " poses) and '" +
                     ref.name + "' (" + std::to_string(ref.size()) +
                     " poses) must be matched pose by pose");
  }
  RpeResult r;
  r.pairs = rpe_pairs(options.pairs_from == RpePairsFrom::kEstimate ? est : ref, options);
  for (const auto& [i, j] : r.pairs) {
    // E = (Q_i⁻¹·Q_j)⁻¹·(P_i⁻¹·P_j): the estimate's motion from i to j seen from the reference's;
    // identity for a perfect estimate. Inverses as evo takes them (transpose of the rotation).
    const Eigen::Matrix4d Q_rel = transpose_inverse(ref.T_w_b[i]) * ref.T_w_b[j];
    const Eigen::Matrix4d P_rel = transpose_inverse(est.T_w_b[i]) * est.T_w_b[j];
    const Eigen::Matrix4d E = transpose_inverse(Q_rel) * P_rel;
    r.translation_m.push_back(E.block<3, 1>(0, 3).norm());
    r.rotation_rad.push_back(rotation_angle_rad(E.block<3, 3>(0, 0)));
  }
  r.translation = compute_stats(r.translation_m);
  r.rotation = compute_stats(r.rotation_rad);
  return r;
}

}  // namespace lpvimo

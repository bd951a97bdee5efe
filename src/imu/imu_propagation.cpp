#include "lpvimo/imu/imu_propagation.hpp"

#include <algorithm>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/imu/preintegration.hpp"
#include "midpoint_step.hpp"

namespace lpvimo {

std::vector<NavState> propagate_states(const NavState& start, const std::vector<ImuSample>& samples,
                                       const std::vector<TimeNs>& times_ns,
                                       const PropagationParams& params) {
  std::vector<NavState> out;
  if (times_ns.empty()) return out;
  if (!std::is_sorted(times_ns.begin(), times_ns.end()) || times_ns.front() < start.t_ns) {
    throw InputError("propagate_states: query stamps must be sorted and >= the start stamp " +
                     std::to_string(start.t_ns) + " ns");
  }
  const Eigen::Vector3d g_w(0.0, 0.0, -params.gravity_mps2);
  NavState x = start;
  ImuSample current = sample_at(samples, start.t_ns);  // InputError if not covered
  sample_at(samples, times_ns.back());
  auto next = std::upper_bound(samples.begin(), samples.end(), start.t_ns,
                               [](TimeNs t, const ImuSample& s) { return t < s.t_ns; });
  // The gap is measured from the last raw sample stepped to (or the start), not from `current`:
  // a query stamp inside an outage makes `current` an interpolated sample there, and the pieces
  // of the outage would each pass the limit (samples at 0 and 0.15 s, limit 0.1 s: queries
  // {0.075, 0.15 s} were two accepted 0.075 s steps, {0.15 s} alone an InputError). So a batch
  // of queries throws exactly when its last query alone does.
  TimeNs gap_from_ns = start.t_ns;
  auto step_to = [&](const ImuSample& s, bool raw) {
    if (s.t_ns == current.t_ns) return;
    if (ns_to_s(s.t_ns - gap_from_ns) > params.max_sample_gap_s) {
      throw InputError("propagate_states: IMU gap from " + std::to_string(gap_from_ns) + " to " +
                       std::to_string(s.t_ns) +
                       " ns exceeds max_sample_gap_s = " + std::to_string(params.max_sample_gap_s));
    }
    imu_detail::midpoint_step(current, s, x.b_a, x.b_g, g_w, x.q_w_b, x.v_w, x.p_w_b);
    current = s;
    if (raw) gap_from_ns = s.t_ns;
  };
  out.reserve(times_ns.size());
  for (const TimeNs t : times_ns) {
    for (; next != samples.end() && next->t_ns <= t; ++next) step_to(*next, true);
    // t lies inside (current, *next): the interpolated sample ends this step and starts the
    // next one. Splitting a step changes the result only at the rule's O(δt³) local error.
    if (t > current.t_ns) step_to(interpolate(current, *next, t), false);
    x.t_ns = t;
    out.push_back(x);
  }
  return out;
}

NavState propagate_state(const NavState& start, const std::vector<ImuSample>& samples, TimeNs t_ns,
                         const PropagationParams& params) {
  return propagate_states(start, samples, {t_ns}, params).front();
}

}  // namespace lpvimo

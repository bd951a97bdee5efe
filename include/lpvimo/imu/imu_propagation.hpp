// IMU-rate propagation of a NavState through raw samples (LiDAR deskew, high-rate output),
// with the midpoint rule of the preintegration and linear interpolation of the samples at
// arbitrary query stamps.
#pragma once

#include <vector>

#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/imu/imu_sample.hpp"

namespace lpvimo {

/// Settings of propagate_states().
struct PropagationParams {
  double gravity_mps2 = 9.81;     ///< g_w = (0, 0, −gravity_mps2)
  double max_sample_gap_s = 0.1;  ///< larger gaps between samples are an InputError
};

/// The states at each stamp of `times_ns` (sorted, ≥ start.t_ns), starting from `start` whose
/// biases are subtracted from the samples and kept. `samples` (sorted) must cover
/// [start.t_ns, times_ns.back()]; otherwise, or for unsorted stamps, InputError.
std::vector<NavState> propagate_states(const NavState& start, const std::vector<ImuSample>& samples,
                                       const std::vector<TimeNs>& times_ns,
                                       const PropagationParams& params = {});

/// One query: the state at t_ns.
NavState propagate_state(const NavState& start, const std::vector<ImuSample>& samples, TimeNs t_ns,
                         const PropagationParams& params = {});

}  // namespace lpvimo

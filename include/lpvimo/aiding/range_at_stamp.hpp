// The range at another sensor's stamp, from the range readings around it.
#pragma once

#include <deque>
#include <optional>

#include "lpvimo/core/time.hpp"
#include "lpvimo/io/dataset.hpp"

namespace lpvimo {

/// The range [m, as read] at t_ns from `readings` (sorted by stamp): interpolated linearly
/// between the two readings around t_ns when both lie within max_gap_s of it, else the one
/// that does; none when no reading is that near. Raw angular flow scales by the distance at its
/// own stamp: a reading taken a state interval later would be a scale error of v_z·Δt/d.
std::optional<double> range_at_stamp(const std::deque<RangeSample>& readings, TimeNs t_ns,
                                     double max_gap_s);

}  // namespace lpvimo

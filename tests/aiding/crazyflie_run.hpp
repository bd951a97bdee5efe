// Test-side helpers for the Crazyflie (UTIL) flights: run the Estimator over a flight, the naive
// dead-reckoning baseline of issue 8 (gyro attitude, ToF height, flow velocity integrated), and
// the first-pose-aligned position ATE against the mocap (docs/results.md protocol, as
// `lpvimo_eval --align origin`).
#pragma once

#include <string>
#include <vector>

#include "lpvimo/backend/estimator_config.hpp"
#include "lpvimo/backend/health.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/eval/pose_trajectory.hpp"

namespace lpvimo::test {

/// The Estimator's per-state output over one flight.
struct FlightRun {
  PoseTrajectory trajectory;     ///< T_w_b of every window state, as lpvimo_run writes it
  std::vector<NavState> states;  ///< the same states with velocity and biases
  Health health;                 ///< after the flush
};

/// Runs the Estimator with `config` over the dataset folder `root` (all sensors replayed).
FlightRun run_flight(const std::string& root, const EstimatorConfig& config);

/// How the baseline integrates the flow velocity.
enum class DeadReckoningDt {
  kGap,    ///< each reading × the time since the previous reading
  kFrame,  ///< each reading × its own frame period (flow0/raw_counts.csv `dt_used`)
  /// each reading rescaled as the fusion does after dropped frames (flow_dropped_frames.hpp,
  /// frame period `dt_used`) × the gap
  kRescaled,
};

/// Naive dead reckoning at the flow rate: attitude = gyro integrated from the first mocap
/// attitude; body velocity from the flow model inverted with the latest ToF range
/// (d = range + offset_m): v_x = d·(flow_x + ω_y), v_y = d·(flow_y − ω_x), zero while d < 0.1 m
/// (on the ground, below the PMW3901's range); horizontal position = ∫R_w_b·v_b dt; height =
/// (range + offset_m)·R22 (ToF along −z_b, tilt corrected). Output every 50 ms.
PoseTrajectory dead_reckoning(const std::string& root, double range_offset_m, DeadReckoningDt dt);

/// Position ATE RMSE [m] of `est` against the flight's mocap, first poses aligned.
double ate_origin_m(const std::string& root, const PoseTrajectory& est);

}  // namespace lpvimo::test

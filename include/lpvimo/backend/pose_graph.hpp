// The global pose graph (docs/backend.md §"Global pose graph"): every window state, as it was
// when it left the sliding window, becomes a node; consecutive nodes are linked by their
// measured relative pose (stiff: it is what the LiDAR/IMU odometry determined well), every node
// is softly anchored to its own value, and the absolute height readings the window fused are
// added again with their ground level as an unknown. Re-solving the whole path at the end lets
// the height readings correct what the window could not: the tilt of the world frame taken at
// the static start (an accelerometer bias looks like a tilt there) and slow height drift.
// The window's map and its online output are not changed; the graph yields a smoothed copy.
//
//   min Σ‖r_rel(T_k, T_k+1)‖² + Σ‖r_anchor(T_k)‖² + Σ ρ(‖r_h(T_k, g_l)‖²)
//   r_rel: backend/relative_pose_factor.hpp, r_anchor: backend/pose_prior_factor.hpp,
//   r_h:   aiding/range_height.hpp (make_range_height_level_factor), g_l one per ground level.
// Gauge: the relative factors leave the whole path free in 6 DOF; heights fix z and the two
// tilt angles when the path has horizontal extent; the anchors (σ ≥ decimetres) fix x, y, yaw
// and any part of the path cut off by a reinitialization, and move nothing else noticeably;
// the first node's anchor holds its position to 1 mm (the world origin stays where it was).
#pragma once

#include <cstddef>
#include <vector>

#include "lpvimo/aiding/range_height.hpp"
#include "lpvimo/aiding/robust_loss.hpp"
#include "lpvimo/core/se3.hpp"
#include "lpvimo/core/time.hpp"

namespace lpvimo {

class ConfigReader;

struct PoseGraphConfig {
  bool enabled = false;  ///< collect nodes and heights; Estimator::smoothed_trajectory()
  /// Per axis σ of the relative pose between consecutive window states [m], [rad].
  double step_position_sigma_m = 1e-4;
  double step_rotation_sigma_rad = 2e-5;
  /// Per axis σ of each node's tie to its own window value [m], [rad].
  double anchor_position_sigma_m = 1.0;
  double anchor_rotation_sigma_rad = 0.1;
  /// A height reading enters only where the ground under the beam is level: the beam end
  /// points within ±flat_window_m of path length fit a slope of at most max_ground_slope
  /// (ramps, and the metre around a step, stay out; see solve_pose_graph).
  double flat_window_m = 1.0;
  double max_ground_slope = 0.02;
  int max_iterations = 30;  ///< Ceres iterations of the one solve (effort bound)
  /// Reads the keys above (optional); ConfigError for values out of range.
  static PoseGraphConfig load(const ConfigReader& section);
  /// The same range checks for a config built in code (solve_pose_graph calls it).
  void validate() const;
};

struct PoseGraphNode {
  TimeNs t_ns = 0;
  SE3 T_w_b;
  /// Linked to the previous node by a relative factor (false after a reinitialization).
  bool follows_previous = true;
};

/// A height reading as the window fused it on the state at t_ns.
struct PoseGraphHeight {
  TimeNs t_ns = 0;  ///< the state it was fused on
  RangeBeam beam;
  double range_m = 0.0;     ///< range plus offset [m]
  int level_id = 0;         ///< GroundLevelTracker::level_id()
  double ground_z_m = 0.0;  ///< the window's ground height then (initial value of the level)
  double sigma_m = 0.02;
};

struct PoseGraphReport {
  std::size_t nodes = 0, relative_factors = 0, height_factors = 0, levels = 0;
  std::size_t unmatched_heights = 0;  ///< readings whose state is not a node (not added)
  std::size_t sloped_heights = 0;     ///< readings where the ground is not level (not added)
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool converged = false;
};

struct SmoothedTrajectory {
  std::vector<PoseGraphNode> poses;
  PoseGraphReport report;
};

/// Solves the graph over `nodes` (in time order) and `heights` (any order) and returns the
/// smoothed poses. InputError for nodes out of time order.
/// The level gate: a ground level is one unknown height, so a reading on a ramp would pull the
/// path towards a level ground. For each reading the beam end's z at the window's pose is
/// regressed on the path length s over the readings with |s − s_i| ≤ flat_window_m; a slope
/// above max_ground_slope drops it. A world-frame tilt of a few mrad (what the graph is there
/// to correct) stays far below 2 %; standing still (s spread < 0.1 m) counts as level.
SmoothedTrajectory solve_pose_graph(const std::vector<PoseGraphNode>& nodes,
                                    const std::vector<PoseGraphHeight>& heights,
                                    const PoseGraphConfig& config,
                                    const RobustLossConfig& height_loss);

}  // namespace lpvimo

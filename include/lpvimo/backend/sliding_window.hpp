// The sliding-window smoother: a bounded window of states {T_w_b, v_w, b_a, b_g}, the factors
// between them, and the marginalization prior left by the states that slid out.
//
// Each optimize() builds a fresh ceres::Problem from the prior and the factors (deterministic,
// and no bookkeeping of removed residual blocks), solved with a bounded number of iterations.
// marginalize_oldest() folds the oldest state and every factor on it into the prior by Schur
// complement (backend/marginalization.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lpvimo/backend/factor.hpp"
#include "lpvimo/backend/marginalization.hpp"
#include "lpvimo/core/nav_state.hpp"
#include "lpvimo/core/pose_manifold.hpp"

namespace lpvimo {

/// One window state as Ceres parameter blocks (layout of docs/conventions.md).
struct WindowState {
  TimeNs t_ns = 0;
  std::array<double, 7> pose{0, 0, 0, 0, 0, 0, 1};  ///< p_w_b, q_w_b (x, y, z, w)
  std::array<double, 3> v_w{0, 0, 0};               ///< [m/s]
  std::array<double, 3> b_a{0, 0, 0};               ///< [m/s²]
  std::array<double, 3> b_g{0, 0, 0};               ///< [rad/s]
  std::array<double, 1> flow_scale{1.0};            ///< optical-flow scale (when estimated)
  bool keyframe = false;                            ///< inserted into the map

  NavState nav_state() const;
  void set(const NavState& s);
};

/// A visual landmark of the window: its inverse depth along the ray of its first observation,
/// made by the camera of its anchor state (vision/reprojection_factor.hpp).
struct WindowLandmark {
  std::uint64_t id = 0;                      ///< the feature track's id
  const WindowState* anchor = nullptr;       ///< the state of the first observation
  std::array<double, 1> inverse_depth{1.0};  ///< [1/m]
};

/// Iteration and cost report of one optimize() call.
struct SolveReport {
  bool usable = false;  ///< Ceres returned a usable solution
  int iterations =
      0;  ///< iterations made (≤ Options::max_iterations; the initial evaluation not counted)
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::string message;
};

class SlidingWindow {
 public:
  struct Options {
    int max_iterations = 10;  ///< Ceres iterations per optimize() (effort bound)
    double function_tolerance = 1e-8;
    double rank_threshold = 1e-12;  ///< relative eigenvalue cut for the prior
    bool with_flow_scale = false;   ///< each state also has a flow-scale block
  };

  explicit SlidingWindow(Options options);
  SlidingWindow(const SlidingWindow&) = delete;
  SlidingWindow& operator=(const SlidingWindow&) = delete;

  /// Appends a state; the returned reference (and its block pointers) stays valid until the
  /// state is marginalized or the window is cleared.
  WindowState& push(const NavState& initial);
  std::size_t size() const { return states_.size(); }
  bool empty() const { return states_.empty(); }
  WindowState& state(std::size_t i) { return *states_[i]; }
  const WindowState& state(std::size_t i) const { return *states_[i]; }
  WindowState& newest() { return *states_.back(); }
  const WindowState& newest() const { return *states_.back(); }

  /// Adds a landmark anchored at `anchor` (a state of the window). Its block stays valid until
  /// the landmark is removed or marginalized with its anchor. Error for a duplicate id, an
  /// anchor outside the window or an inverse depth that is not positive and finite.
  WindowLandmark& add_landmark(std::uint64_t id, const WindowState& anchor, double inverse_depth);
  /// The landmark of track `id`, or null.
  WindowLandmark* landmark(std::uint64_t id);
  const WindowLandmark* landmark(std::uint64_t id) const;
  std::size_t num_landmarks() const { return landmarks_.size(); }
  /// Removes a landmark and every factor that reads it (an outlier); false if unknown.
  bool remove_landmark(std::uint64_t id);
  /// Ids of the landmarks, in creation order.
  std::vector<std::uint64_t> landmark_ids() const;

  /// Adds a factor; every block it reads must belong to a state or a landmark in the window.
  void add_factor(Factor factor);
  std::size_t num_factors() const { return factors_.size(); }
  bool has_prior() const { return prior_.has_value(); }

  /// Optimizes all states with at most Options::max_iterations iterations.
  SolveReport optimize();

  /// Folds the oldest state, and the landmarks anchored at it, into the prior and removes them
  /// with their factors. (A caller that wants a landmark dropped instead removes it first.)
  void marginalize_oldest();

  /// 15×15 covariance of the newest state in [δp, δθ, δv, δb_a, δb_g]: the inverse of its
  /// marginal information over the whole window and prior (directions without information get
  /// a huge, finite variance).
  Eigen::Matrix<double, 15, 15> newest_covariance() const;

  /// A velocity error common to the whole history (what the camera's velocity check
  /// finds): every state's v_w += dv_w and position += dv_w·(t − t_oldest), and the prior's
  /// linearization point of those blocks with them (its mean moves, its information stays).
  /// The IMU factors do not change: v_i, v_j and p_j − p_i − v_i·Δt shift together.
  void shift_velocity(const Eigen::Vector3d& dv_w);

  /// Drops every state, factor and the prior (after a reinitialization).
  void clear();

  /// The parameter blocks of a state (pose, v_w, b_a, b_g[, flow_scale]) with their manifolds.
  std::vector<ParameterBlock> blocks_of(const WindowState& s) const;

 private:
  std::vector<ParameterBlock> all_blocks() const;
  /// Whether `block` is a parameter block of a state or a landmark in the window.
  bool owns_block(const double* block) const;
  std::vector<Factor> factors_with_prior() const;

  Options options_;
  PoseManifold pose_manifold_;
  std::deque<std::unique_ptr<WindowState>> states_;
  std::deque<std::unique_ptr<WindowLandmark>> landmarks_;
  std::vector<Factor> factors_;
  std::optional<MarginalizationPrior> prior_;
};

}  // namespace lpvimo

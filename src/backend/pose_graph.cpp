#include "lpvimo/backend/pose_graph.hpp"

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "lpvimo/backend/pose_prior_factor.hpp"
#include "lpvimo/backend/relative_pose_factor.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/pose_manifold.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {

namespace {
void check(const PoseGraphConfig& c, const std::function<std::string(const std::string&)>& where) {
  for (const auto& [k, v] : {std::pair{"step_position_sigma_m", c.step_position_sigma_m},
                             {"step_rotation_sigma_rad", c.step_rotation_sigma_rad},
                             {"anchor_position_sigma_m", c.anchor_position_sigma_m},
                             {"anchor_rotation_sigma_rad", c.anchor_rotation_sigma_rad},
                             {"flat_window_m", c.flat_window_m},
                             {"max_ground_slope", c.max_ground_slope}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw ConfigError(where(k) + ": must be > 0 and finite (got " + message_number(v) + ")");
    }
  }
  if (c.max_iterations < 1) throw ConfigError(where("max_iterations") + ": must be ≥ 1");
}
}  // namespace

PoseGraphConfig PoseGraphConfig::load(const ConfigReader& r) {
  PoseGraphConfig c;
  r.get("enabled", c.enabled);
  r.get("step_position_sigma_m", c.step_position_sigma_m);
  r.get("step_rotation_sigma_rad", c.step_rotation_sigma_rad);
  r.get("anchor_position_sigma_m", c.anchor_position_sigma_m);
  r.get("anchor_rotation_sigma_rad", c.anchor_rotation_sigma_rad);
  r.get("flat_window_m", c.flat_window_m);
  r.get("max_ground_slope", c.max_ground_slope);
  r.get("max_iterations", c.max_iterations);
  check(c, [&r](const std::string& key) { return r.where(key); });
  return c;
}

void PoseGraphConfig::validate() const {
  check(*this, [](const std::string& key) { return "PoseGraphConfig: key '" + key + "'"; });
}

namespace {

std::array<double, 7> to_block(const SE3& T) {
  const Eigen::Vector3d& p = T.translation();
  const Eigen::Quaterniond& q = T.quaternion();
  return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
}

SE3 from_block(const std::array<double, 7>& x) {
  return SE3(Eigen::Quaterniond(x[6], x[3], x[4], x[5]).normalized(),
             Eigen::Vector3d(x[0], x[1], x[2]));
}

constexpr double kFirstPositionSigmaM = 1e-3;

struct MatchedHeight {
  const PoseGraphHeight* h;
  std::size_t node;
  double s_m;  ///< path length at the node
  double z_m;  ///< beam end z at the window's pose
};

// Flags the readings whose neighbourhood (|s − s_i| ≤ window) fits a ground slope above
// max_slope (least squares of z on s, centred on reading i: no cancellation on long paths).
// `m` is sorted by s; O(n · readings per window).
std::vector<bool> level_ground(const std::vector<MatchedHeight>& m, double window,
                               double max_slope) {
  std::vector<bool> level(m.size(), true);
  std::size_t lo = 0, hi = 0;  // the window is [lo, hi)
  for (std::size_t i = 0; i < m.size(); ++i) {
    while (m[lo].s_m < m[i].s_m - window) ++lo;
    while (hi < m.size() && m[hi].s_m <= m[i].s_m + window) ++hi;
    double n = 0, ss = 0, sz = 0, sss = 0, ssz = 0;
    for (std::size_t j = lo; j < hi; ++j) {
      const double ds = m[j].s_m - m[i].s_m, dz = m[j].z_m - m[i].z_m;
      n += 1, ss += ds, sz += dz, sss += ds * ds, ssz += ds * dz;
    }
    const double var_s = sss / n - (ss / n) * (ss / n);
    if (var_s < 0.1 * 0.1 / 12.0) continue;  // (almost) standing still: s spread < 0.1 m
    const double slope = (ssz / n - (ss / n) * (sz / n)) / var_s;
    level[i] = std::abs(slope) <= max_slope;
  }
  return level;
}

}  // namespace

SmoothedTrajectory solve_pose_graph(const std::vector<PoseGraphNode>& nodes,
                                    const std::vector<PoseGraphHeight>& heights,
                                    const PoseGraphConfig& config,
                                    const RobustLossConfig& height_loss) {
  config.validate();
  SmoothedTrajectory out;
  PoseGraphReport& rep = out.report;
  rep.nodes = nodes.size();
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (!nodes[k].T_w_b.all_finite()) {
      throw InputError("solve_pose_graph: node " + std::to_string(k) +
                       " (t = " + std::to_string(nodes[k].t_ns) + " ns) has a non-finite pose");
    }
  }
  for (const PoseGraphHeight& h : heights) {
    if (!std::isfinite(h.range_m) || !std::isfinite(h.ground_z_m) || !(h.sigma_m > 0.0)) {
      throw InputError("solve_pose_graph: the height reading at t = " + std::to_string(h.t_ns) +
                       " ns has a non-finite range or ground, or a σ that is not > 0");
    }
  }
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    if (nodes[k].t_ns <= nodes[k - 1].t_ns) {
      throw InputError("solve_pose_graph: node " + std::to_string(k) + " (t = " +
                       std::to_string(nodes[k].t_ns) + " ns) not after the previous one");
    }
  }
  if (nodes.empty()) return out;

  std::vector<std::array<double, 7>> x(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) x[k] = to_block(nodes[k].T_w_b);

  // The cost functions and losses are shared_ptrs kept alive here; the problem only borrows.
  std::vector<std::shared_ptr<ceres::CostFunction>> costs;
  const std::shared_ptr<ceres::LossFunction> loss = make_robust_loss(height_loss);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  PoseManifold manifold;
  const auto add = [&](std::shared_ptr<ceres::CostFunction> cost, ceres::LossFunction* l,
                       std::vector<double*> blocks) {
    problem.AddResidualBlock(cost.get(), l, blocks);
    costs.push_back(std::move(cost));
  };

  Matrix6d W_anchor = Matrix6d::Zero();
  W_anchor.diagonal() << Eigen::Vector3d::Constant(1.0 / config.anchor_position_sigma_m),
      Eigen::Vector3d::Constant(1.0 / config.anchor_rotation_sigma_rad);
  // The first node keeps its position (the world origin, as in the window's own gauge); its
  // attitude is as free as every other node's.
  Matrix6d W_first = W_anchor;
  W_first.diagonal().head<3>().setConstant(1.0 / kFirstPositionSigmaM);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    problem.AddParameterBlock(x[k].data(), 7, &manifold);
    add(make_pose_prior_factor(nodes[k].T_w_b, k == 0 ? W_first : W_anchor), nullptr,
        {x[k].data()});
    if (k > 0 && nodes[k].follows_previous) {
      add(make_relative_pose_factor(nodes[k - 1].T_w_b.inverse() * nodes[k].T_w_b,
                                    config.step_position_sigma_m, config.step_rotation_sigma_rad),
          nullptr, {x[k - 1].data(), x[k].data()});
      ++rep.relative_factors;
    }
  }

  // Path length at every node (restarting nothing at a chain break: only local differences
  // of s are used).
  std::vector<double> s_m(nodes.size(), 0.0);
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    s_m[k] = s_m[k - 1] + (nodes[k].T_w_b.translation() - nodes[k - 1].T_w_b.translation()).norm();
  }
  std::vector<MatchedHeight> matched;
  for (const PoseGraphHeight& h : heights) {
    const auto it = std::lower_bound(nodes.begin(), nodes.end(), h.t_ns,
                                     [](const PoseGraphNode& n, TimeNs t) { return n.t_ns < t; });
    if (it == nodes.end() || it->t_ns != h.t_ns) {
      ++rep.unmatched_heights;
      continue;
    }
    const auto k = static_cast<std::size_t>(it - nodes.begin());
    const SE3& T = nodes[k].T_w_b;
    matched.push_back({&h, k, s_m[k], (T * (h.beam.p_b_r + h.range_m * h.beam.u_b)).z()});
  }
  std::stable_sort(matched.begin(), matched.end(),
                   [](const MatchedHeight& a, const MatchedHeight& b) { return a.s_m < b.s_m; });
  const std::vector<bool> level =
      level_ground(matched, config.flat_window_m, config.max_ground_slope);

  // One unknown per ground level, initialised at the window's value of its first reading.
  std::map<int, double> levels;
  for (std::size_t i = 0; i < matched.size(); ++i) {
    if (!level[i]) {
      ++rep.sloped_heights;
      continue;
    }
    const PoseGraphHeight& h = *matched[i].h;
    double* g = &levels.try_emplace(h.level_id, h.ground_z_m).first->second;
    add(make_range_height_level_factor(h.beam, h.range_m, h.sigma_m), loss.get(),
        {x[matched[i].node].data(), g});
    ++rep.height_factors;
  }
  rep.levels = levels.size();

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = config.max_iterations;
  so.function_tolerance = 1e-12;  // the tilt is a weakly curved direction: do not stop early
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 0.0;
  so.num_threads = 1;  // deterministic
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  // summary.iterations starts with Ceres' iteration 0 (none when the solve was refused).
  rep.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  rep.initial_cost = summary.initial_cost;
  rep.final_cost = summary.final_cost;
  rep.converged = summary.termination_type == ceres::CONVERGENCE;

  out.poses = nodes;
  for (std::size_t k = 0; k < nodes.size(); ++k) out.poses[k].T_w_b = from_block(x[k]);
  return out;
}

}  // namespace lpvimo

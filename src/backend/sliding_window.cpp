#include "lpvimo/backend/sliding_window.hpp"

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

NavState WindowState::nav_state() const {
  NavState s;
  s.t_ns = t_ns;
  s.p_w_b = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  s.q_w_b = Eigen::Quaterniond(pose[6], pose[3], pose[4], pose[5]).normalized();
  s.v_w = Eigen::Vector3d(v_w.data());
  s.b_a = Eigen::Vector3d(b_a.data());
  s.b_g = Eigen::Vector3d(b_g.data());
  return s;
}

void WindowState::set(const NavState& s) {
  t_ns = s.t_ns;
  const Eigen::Quaterniond q = s.q_w_b.normalized();
  pose = {s.p_w_b.x(), s.p_w_b.y(), s.p_w_b.z(), q.x(), q.y(), q.z(), q.w()};
  v_w = {s.v_w.x(), s.v_w.y(), s.v_w.z()};
  b_a = {s.b_a.x(), s.b_a.y(), s.b_a.z()};
  b_g = {s.b_g.x(), s.b_g.y(), s.b_g.z()};
}

SlidingWindow::SlidingWindow(Options options) : options_(options) {}

WindowState& SlidingWindow::push(const NavState& initial) {
  if (!initial.is_valid()) throw InputError("SlidingWindow::push: non-finite initial state");
  if (!states_.empty() && initial.t_ns <= states_.back()->t_ns) {
    throw InputError("SlidingWindow::push: state stamps must increase");
  }
  states_.push_back(std::make_unique<WindowState>());
  states_.back()->set(initial);
  return *states_.back();
}

std::vector<ParameterBlock> SlidingWindow::blocks_of(const WindowState& s) const {
  auto& m = const_cast<WindowState&>(s);  // blocks are handed to Ceres as mutable pointers
  std::vector<ParameterBlock> b = {{m.pose.data(), 7, &pose_manifold_},
                                   {m.v_w.data(), 3, nullptr},
                                   {m.b_a.data(), 3, nullptr},
                                   {m.b_g.data(), 3, nullptr}};
  if (options_.with_flow_scale) b.push_back({m.flow_scale.data(), 1, nullptr});
  return b;
}

// Landmarks first, so that the newest state's blocks stay the last columns (newest_covariance).
std::vector<ParameterBlock> SlidingWindow::all_blocks() const {
  std::vector<ParameterBlock> out;
  for (const auto& l : landmarks_) out.push_back({l->inverse_depth.data(), 1, nullptr});
  for (const auto& s : states_) {
    const auto b = blocks_of(*s);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

WindowLandmark& SlidingWindow::add_landmark(std::uint64_t id, const WindowState& anchor,
                                            double inverse_depth) {
  if (landmark(id)) throw Error("SlidingWindow::add_landmark: duplicate landmark id");
  if (std::none_of(states_.begin(), states_.end(),
                   [&](const auto& s) { return s.get() == &anchor; })) {
    throw Error("SlidingWindow::add_landmark: the anchor is not a state of the window");
  }
  if (!(inverse_depth > 0.0) || !std::isfinite(inverse_depth)) {
    throw InputError("SlidingWindow::add_landmark: inverse depth must be positive and finite");
  }
  landmarks_.push_back(std::make_unique<WindowLandmark>());
  WindowLandmark& l = *landmarks_.back();
  l.id = id;
  l.anchor = &anchor;
  l.inverse_depth[0] = inverse_depth;
  return l;
}

WindowLandmark* SlidingWindow::landmark(std::uint64_t id) {
  return const_cast<WindowLandmark*>(std::as_const(*this).landmark(id));
}

const WindowLandmark* SlidingWindow::landmark(std::uint64_t id) const {
  for (const auto& l : landmarks_) {
    if (l->id == id) return l.get();
  }
  return nullptr;
}

bool SlidingWindow::owns_block(const double* block) const {
  for (const auto& l : landmarks_) {
    if (l->inverse_depth.data() == block) return true;
  }
  for (const auto& s : states_) {
    for (const ParameterBlock& b : blocks_of(*s)) {
      if (b.data == block) return true;
    }
  }
  return false;
}

std::vector<std::uint64_t> SlidingWindow::landmark_ids() const {
  std::vector<std::uint64_t> ids;
  for (const auto& l : landmarks_) ids.push_back(l->id);
  return ids;
}

bool SlidingWindow::remove_landmark(std::uint64_t id) {
  const auto it = std::find_if(landmarks_.begin(), landmarks_.end(),
                               [id](const auto& l) { return l->id == id; });
  if (it == landmarks_.end()) return false;
  double* block = (*it)->inverse_depth.data();
  factors_.erase(std::remove_if(factors_.begin(), factors_.end(),
                                [block](const Factor& f) {
                                  return std::find(f.blocks.begin(), f.blocks.end(), block) !=
                                         f.blocks.end();
                                }),
                 factors_.end());
  landmarks_.erase(it);
  return true;
}

void SlidingWindow::add_factor(Factor factor) {
  for (const double* p : factor.blocks) {
    if (!owns_block(p)) {
      throw Error("SlidingWindow::add_factor: block is not part of the window (state or landmark)");
    }
  }
  factors_.push_back(std::move(factor));
}

std::vector<Factor> SlidingWindow::factors_with_prior() const {
  std::vector<Factor> all = factors_;
  if (prior_ && prior_->J.rows() > 0) all.push_back(prior_->make_factor());
  return all;
}

SolveReport SlidingWindow::optimize() {
  SolveReport report;
  if (states_.empty()) return report;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const auto& b : all_blocks()) {
    problem.AddParameterBlock(b.data, b.ambient_size);
    if (b.manifold) problem.SetManifold(b.data, const_cast<ceres::Manifold*>(b.manifold));
  }
  // The prior's cost must outlive the solve: keep the factors alive here.
  const std::vector<Factor> factors = factors_with_prior();
  for (const auto& f : factors) problem.AddResidualBlock(f.cost.get(), f.loss.get(), f.blocks);

  ceres::Solver::Options so;
  // The window is block-banded (the IMU factors tie neighbours, the prior only the states it
  // was marginalized onto), so sparse normal equations are far cheaper than a dense Jacobian:
  // traj17 with imu_flow.yaml (20 states of 16 parameters) 47 -> 6 ms per state, same result to
  // 1e-6 m (docs/backend.md, per scan, step 6).
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  report.usable = summary.IsSolutionUsable();
  // summary.iterations starts with Ceres' iteration 0, the evaluation at the initial values.
  report.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.message = summary.message;
  return report;
}

void SlidingWindow::marginalize_oldest() {
  if (states_.empty()) return;
  const WindowState& oldest = *states_.front();
  std::vector<double*> drop;
  for (const auto& b : blocks_of(oldest)) drop.push_back(b.data);
  // A landmark anchored at the oldest state has no ray left to hang on: it goes too, its
  // observations from the other states into the prior (VINS-Mono marginalizes them likewise).
  for (const auto& l : landmarks_) {
    if (l->anchor == &oldest) drop.push_back(l->inverse_depth.data());
  }
  const auto touches_oldest = [&](const Factor& f) {
    return std::any_of(f.blocks.begin(), f.blocks.end(), [&](double* p) {
      return std::find(drop.begin(), drop.end(), p) != drop.end();
    });
  };
  if (states_.size() > 1) {
    // The new prior replaces the old one, so the old one is always folded in, even when it does
    // not touch the dropped blocks (marginalize() alone would leave it out, and its information
    // would be lost). Re-linearizing it at the current estimate keeps that information: it is
    // r₀ + J·(x ⊟ x̄), linear in the tangent, so its H = (J·D)ᵀ(J·D), with D = d(x ⊟ x̄)/dδ
    // the identity on Euclidean blocks and J_r⁻¹ of the rotation offset on poses; its gradient
    // moves to the current estimate, where the new prior's x̄ lies. When the old prior touches
    // the dropped blocks this is what happened before (same factors, same order).
    std::vector<Factor> carried;
    if (prior_ && prior_->J.rows() > 0) carried.push_back(prior_->make_factor());
    prior_ = marginalize(factors_, carried, all_blocks(), drop, options_.rank_threshold);
    // Nothing kept connected to the dropped state (and no old prior): no prior at all.
    if (prior_->blocks.empty()) prior_.reset();
  } else {
    prior_.reset();
  }
  factors_.erase(std::remove_if(factors_.begin(), factors_.end(), touches_oldest), factors_.end());
  landmarks_.erase(std::remove_if(landmarks_.begin(), landmarks_.end(),
                                  [&](const auto& l) { return l->anchor == &oldest; }),
                   landmarks_.end());
  states_.pop_front();
}

Eigen::Matrix<double, 15, 15> SlidingWindow::newest_covariance() const {
  if (states_.empty()) throw Error("SlidingWindow::newest_covariance: empty window");
  // The newest state's marginal covariance is the bottom-right 15×15 block of H⁻¹ over the
  // whole window (prior included): solve H·X = [0; I] with a Cholesky-type factorization.
  const std::vector<ParameterBlock> order = all_blocks();
  const std::vector<Factor> factors = factors_with_prior();
  std::vector<const Factor*> ptrs;
  for (const auto& f : factors) ptrs.push_back(&f);
  const LinearSystem sys = build_linear_system(ptrs, order);
  const int n = static_cast<int>(sys.H.rows());
  // The newest state's blocks are the last columns; its 15 navigation dimensions come first.
  const int first = n - (options_.with_flow_scale ? 16 : 15);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 15);
  rhs.middleRows(first, 15).setIdentity();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(sys.H);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
    const Eigen::MatrixXd X = ldlt.solve(rhs);
    if (X.allFinite() && X.middleRows(first, 15).diagonal().minCoeff() > 0.0) {
      Eigen::Matrix<double, 15, 15> P = X.middleRows(first, 15);
      return 0.5 * (P + P.transpose());
    }
  }
  // Rank-deficient window (no gauge yet): Schur complement and a floored eigen-inverse, so
  // directions without information get a huge, finite variance instead of a misleading zero.
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  schur_complement(sys.H, sys.g, first, options_.rank_threshold, &H, &g);
  H = H.topLeftCorner(15, 15).eval();  // the flow scale, if any, is left out (conditioning only)
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  const double max_s = std::max(es.eigenvalues().maxCoeff(), 0.0);
  const double floor = std::max(options_.rank_threshold * max_s, 1e-300);
  Eigen::VectorXd var = es.eigenvalues();
  for (int i = 0; i < var.size(); ++i) var[i] = 1.0 / std::max(var[i], floor);
  return es.eigenvectors() * var.asDiagonal() * es.eigenvectors().transpose();
}

void SlidingWindow::shift_velocity(const Eigen::Vector3d& dv_w) {
  if (states_.empty()) return;
  const TimeNs t0_ns = states_.front()->t_ns;
  for (auto& s : states_) {
    const double dt_s = ns_to_s(s->t_ns - t0_ns);
    const Eigen::Vector3d dp_w = dv_w * dt_s;
    if (prior_) {
      for (std::size_t b = 0; b < prior_->blocks.size(); ++b) {
        if (prior_->blocks[b].data == s->v_w.data()) prior_->linearization[b].head<3>() += dv_w;
        if (prior_->blocks[b].data == s->pose.data()) prior_->linearization[b].head<3>() += dp_w;
      }
    }
    for (int a = 0; a < 3; ++a) {
      s->v_w[a] += dv_w[a];
      s->pose[a] += dp_w[a];
    }
  }
}

void SlidingWindow::clear() {
  landmarks_.clear();
  states_.clear();
  factors_.clear();
  prior_.reset();
}

}  // namespace lpvimo

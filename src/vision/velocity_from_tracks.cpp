#include "lpvimo/vision/velocity_from_tracks.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

struct View {
  Eigen::Matrix3d R_cw;
  Eigen::Vector3d centre_w;
  double t_s = 0.0;
  Eigen::Vector2d xy;
};

struct Track {
  std::vector<View> views;                          // views[0] is the anchor
  Eigen::Vector3d theta = Eigen::Vector3d::Zero();  // (m_x, m_y, ρ): anchor ray, inverse depth
  bool inlier = true;
};

using Matrix23 = Eigen::Matrix<double, 2, 3>;

// The camera-v point of the landmark θ anchored at a, at δv (header model).
Eigen::Vector3d point_in_view(const View& a, const View& v, const Eigen::Vector3d& dv,
                              const Eigen::Vector3d& theta) {
  const Eigen::Vector3d ray_a(theta.x(), theta.y(), 1.0);
  return v.R_cw *
         (a.centre_w - v.centre_w + dv * (a.t_s - v.t_s) + a.R_cw.transpose() * ray_a / theta.z());
}

// Residual and Jacobians of view v (header model); the caller checks the depth first.
void residual_of(const View& a, const View& v, const Eigen::Vector3d& dv,
                 const Eigen::Vector3d& theta, Eigen::Vector2d* r, Matrix23* J_v,
                 Matrix23* J_theta) {
  const Eigen::Vector3d P = point_in_view(a, v, dv, theta);
  const double iz = 1.0 / P.z();
  *r = P.head<2>() * iz - v.xy;
  Matrix23 J_pi;
  J_pi << iz, 0.0, -P.x() * iz * iz, 0.0, iz, -P.y() * iz * iz;
  if (J_v) *J_v = J_pi * v.R_cw * (a.t_s - v.t_s);
  if (J_theta) {
    const double rho = theta.z();
    const Eigen::Matrix3d R_kw_wa = v.R_cw * a.R_cw.transpose();
    Eigen::Matrix3d dP;
    dP.leftCols<2>() = R_kw_wa.leftCols<2>() / rho;
    dP.col(2) = -R_kw_wa * Eigen::Vector3d(theta.x(), theta.y(), 1.0) / (rho * rho);
    *J_theta = J_pi * dP;
  }
}

View view_of(const TimedView& v) {
  return {v.T_w_c.rotation().transpose(), v.T_w_c.translation(), v.t_s, v.xy};
}

double huber_cost(double e2, double k) {
  return e2 <= k * k ? e2 : 2.0 * k * std::sqrt(e2) - k * k;
}

class Solver {
 public:
  // With `free_dv` false δv stays where it starts and only the landmarks move.
  Solver(std::vector<Track>& tracks, const VelocityFromTracksConfig& c, bool free_dv)
      : tracks_(tracks), c_(c), free_dv_(free_dv) {}

  // The Huber cost of one track; a view that sees the point closer than min_depth_m (or
  // behind) costs as an error of 10 outlier_rad, so that a step cannot buy its way through a
  // camera.
  double track_cost(const Track& tr, const Eigen::Vector3d& dv, const Eigen::Vector3d& theta,
                    bool* behind) const {
    double cost = 0.0;
    const double penalty = huber_cost(std::pow(10.0 * c_.outlier_rad, 2), c_.huber_rad);
    *behind = false;
    for (const View& v : tr.views) {
      const Eigen::Vector3d P = point_in_view(tr.views.front(), v, dv, theta);
      if (!(P.z() >= c_.min_depth_m)) {
        *behind = true;
        cost += penalty;
        continue;
      }
      cost += huber_cost((P.head<2>() / P.z() - v.xy).squaredNorm(), c_.huber_rad);
    }
    return cost;
  }

  double total_cost(const Eigen::Vector3d& dv) const {
    double cost = 0.0;
    bool behind = false;
    for (const Track& tr : tracks_) {
      if (tr.inlier) cost += track_cost(tr, dv, tr.theta, &behind);
    }
    return cost;
  }

  // Each inlier's landmark on its anchor ray at the best of a geometric ladder of depths, δv
  // fixed. A track no depth of which is in front of all its views is dropped, or with
  // `keep_behind` kept at its cheapest depth (its behind views cost the penalty).
  void initialize_landmarks(const Eigen::Vector3d& dv, bool keep_behind = false) {
    for (Track& tr : tracks_) {
      if (!tr.inlier) continue;
      const Eigen::Vector2d& xy = tr.views.front().xy;
      double best = std::numeric_limits<double>::infinity();
      for (double d = std::max(0.5, 2.0 * c_.min_depth_m); d <= c_.max_depth_m; d *= 1.5) {
        const Eigen::Vector3d theta(xy.x(), xy.y(), 1.0 / d);
        bool behind = false;
        const double cost = track_cost(tr, dv, theta, &behind);
        if ((keep_behind || !behind) && cost < best) {
          best = cost;
          tr.theta = theta;
        }
      }
      tr.inlier = std::isfinite(best);
    }
  }

  // Gauss-Newton normal equations at (δv, θ): the δv block, and per track its coupling, its
  // θθ block and its gradient; Huber weights (IRLS). Tracks with a view behind a camera are
  // left out of this linearization.
  struct Normal {
    Eigen::Matrix3d H_vv = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g_v = Eigen::Vector3d::Zero();
    std::vector<Eigen::Matrix3d> H_vt, H_tt;
    std::vector<Eigen::Vector3d> g_t;
    std::vector<bool> used;
  };

  Normal linearize(const Eigen::Vector3d& dv) const {
    Normal n;
    n.H_vt.assign(tracks_.size(), Eigen::Matrix3d::Zero());
    n.H_tt.assign(tracks_.size(), Eigen::Matrix3d::Zero());
    n.g_t.assign(tracks_.size(), Eigen::Vector3d::Zero());
    n.used.assign(tracks_.size(), false);
    for (std::size_t j = 0; j < tracks_.size(); ++j) {
      const Track& tr = tracks_[j];
      bool behind = false;
      if (!tr.inlier) continue;
      track_cost(tr, dv, tr.theta, &behind);
      if (behind) continue;
      n.used[j] = true;
      for (const View& v : tr.views) {
        Eigen::Vector2d r;
        Matrix23 J_v, J_t;
        residual_of(tr.views.front(), v, dv, tr.theta, &r, &J_v, &J_t);
        const double e = r.norm();
        const double w = e <= c_.huber_rad ? 1.0 : c_.huber_rad / e;
        n.H_vv += w * J_v.transpose() * J_v;
        n.g_v += w * J_v.transpose() * r;
        n.H_vt[j] += w * J_v.transpose() * J_t;
        n.H_tt[j] += w * J_t.transpose() * J_t;
        n.g_t[j] += w * J_t.transpose() * r;
      }
    }
    return n;
  }

  // The information of δv with the landmarks eliminated (no damping).
  Eigen::Matrix3d information(const Eigen::Vector3d& dv) const {
    const Normal n = linearize(dv);
    Eigen::Matrix3d S = n.H_vv;
    for (std::size_t j = 0; j < tracks_.size(); ++j) {
      if (!n.used[j]) continue;
      S -= n.H_vt[j] * n.H_tt[j].ldlt().solve(n.H_vt[j].transpose());
    }
    return 0.5 * (S + S.transpose());
  }

  // Levenberg-Marquardt from dv; the landmarks are updated in place.
  Eigen::Vector3d solve(Eigen::Vector3d dv) {
    double lambda = 1e-3;
    double cost = total_cost(dv);
    std::vector<Eigen::Matrix3d> H_tt_inv(tracks_.size());
    for (int it = 0; it < c_.iterations; ++it) {
      const Normal n = linearize(dv);
      Eigen::Matrix3d S = n.H_vv;
      S.diagonal() *= 1.0 + lambda;
      S.diagonal().array() += 1e-12;
      Eigen::Vector3d g = n.g_v;
      for (std::size_t j = 0; j < tracks_.size(); ++j) {
        if (!n.used[j]) continue;
        Eigen::Matrix3d H = n.H_tt[j];
        H.diagonal() *= 1.0 + lambda;
        H.diagonal().array() += 1e-12;
        H_tt_inv[j] = H.inverse();
        S -= n.H_vt[j] * H_tt_inv[j] * n.H_vt[j].transpose();
        g -= n.H_vt[j] * H_tt_inv[j] * n.g_t[j];
      }
      // The dynamic-size LDLT is the one the measured runs used (docs/results.md); the
      // fixed-size one rounds differently, and a visual-inertial run amplifies the last bit.
      const Eigen::Vector3d step_v =
          free_dv_ ? Eigen::Vector3d(-Eigen::MatrixXd(S).ldlt().solve(g)) : Eigen::Vector3d::Zero();
      if (!step_v.allFinite()) break;
      const Eigen::Vector3d dv_new = dv + step_v;
      std::vector<Eigen::Vector3d> theta_old(tracks_.size());
      for (std::size_t j = 0; j < tracks_.size(); ++j) {
        Track& tr = tracks_[j];
        theta_old[j] = tr.theta;
        if (!n.used[j]) continue;
        tr.theta -= H_tt_inv[j] * (n.g_t[j] + n.H_vt[j].transpose() * step_v);
        // The inverse depth kept between the far limit and the near one.
        tr.theta.z() = std::clamp(tr.theta.z(), 1.0 / c_.max_depth_m, 1.0 / c_.min_depth_m);
      }
      const double new_cost = total_cost(dv_new);
      if (new_cost < cost) {
        const bool converged = cost - new_cost < 1e-10 * cost;
        dv = dv_new;
        cost = new_cost;
        lambda = std::max(lambda / 3.0, 1e-9);
        if (converged) break;
      } else {
        for (std::size_t j = 0; j < tracks_.size(); ++j) tracks_[j].theta = theta_old[j];
        lambda *= 4.0;
        if (lambda > 1e8) break;
      }
    }
    return dv;
  }

  // Drops the tracks with a view behind a camera or an error above outlier_rad; returns how
  // many it dropped.
  int drop_outliers(const Eigen::Vector3d& dv) {
    int dropped = 0;
    for (Track& tr : tracks_) {
      if (!tr.inlier) continue;
      bool bad = false;
      for (std::size_t k = 0; k < tr.views.size() && !bad; ++k) {
        const Eigen::Vector3d P = point_in_view(tr.views.front(), tr.views[k], dv, tr.theta);
        bad = !(P.z() >= c_.min_depth_m) ||
              (P.head<2>() / P.z() - tr.views[k].xy).norm() > c_.outlier_rad;
      }
      if (bad) {
        tr.inlier = false;
        ++dropped;
      }
    }
    return dropped;
  }

 private:
  std::vector<Track>& tracks_;
  const VelocityFromTracksConfig& c_;
  bool free_dv_;
};

void validate(const std::vector<std::vector<TimedView>>& tracks,
              const VelocityFromTracksConfig& c) {
  for (const auto& views : tracks) {
    for (const TimedView& v : views) {
      if (!v.xy.allFinite() || !std::isfinite(v.t_s) || !v.T_w_c.translation().allFinite() ||
          !v.T_w_c.quaternion().coeffs().allFinite()) {
        throw InputError("velocity_from_tracks: non-finite view (pose, time or normalized point)");
      }
    }
  }
  if (c.iterations < 1 || !(c.huber_rad > 0.0) || !(c.outlier_rad > 0.0) ||
      !(c.min_depth_m > 0.0) || !(c.max_depth_m > c.min_depth_m) || c.min_tracks < 1) {
    throw InputError(
        "velocity_from_tracks: config needs iterations >= 1, huber_rad > 0, outlier_rad > 0, "
        "0 < min_depth_m < max_depth_m and min_tracks >= 1");
  }
}

}  // namespace

VelocityFromTracks velocity_from_tracks(const std::vector<std::vector<TimedView>>& tracks,
                                        const VelocityFromTracksConfig& config) {
  validate(tracks, config);
  std::vector<Track> ts;
  for (const auto& views : tracks) {
    if (views.size() < 2) continue;
    const bool one_time = std::all_of(views.begin(), views.end(),
                                      [&](const TimedView& v) { return v.t_s == views[0].t_s; });
    if (one_time) continue;
    Track tr;
    for (const TimedView& v : views) tr.views.push_back(view_of(v));
    ts.push_back(std::move(tr));
  }

  VelocityFromTracks out;
  Solver solver(ts, config, true);
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  solver.initialize_landmarks(dv);
  dv = solver.solve(dv);
  out.tracks_dropped = solver.drop_outliers(dv);
  // Second pass without the outliers, each depth searched again at the first pass's velocity
  // (a depth pulled by an outlier restarts); a third when the second dropped more.
  solver.initialize_landmarks(dv);
  dv = solver.solve(dv);
  if (const int more = solver.drop_outliers(dv); more > 0) {
    out.tracks_dropped += more;
    dv = solver.solve(dv);
  }

  // The likelihood ratio against the window's own velocity: the same inliers' landmarks fitted
  // with δv = 0 (each from its depth ladder again, so that neither fit inherits the other's
  // basin; a track that no depth puts in front of its cameras there pays the penalty).
  out.cost = solver.total_cost(dv);
  {
    std::vector<Track> held = ts;
    Solver at_zero(held, config, false);
    at_zero.initialize_landmarks(Eigen::Vector3d::Zero(), true);
    at_zero.solve(Eigen::Vector3d::Zero());
    out.cost_at_zero = at_zero.total_cost(Eigen::Vector3d::Zero());
  }

  double sum2 = 0.0;
  int n = 0;
  for (const Track& tr : ts) {
    if (!tr.inlier) continue;
    ++out.tracks_used;
    for (const View& v : tr.views) {
      const Eigen::Vector3d P = point_in_view(tr.views.front(), v, dv, tr.theta);
      sum2 += (P.head<2>() / P.z() - v.xy).squaredNorm();
      ++n;
    }
  }
  out.rms_rad = n > 0 ? std::sqrt(sum2 / n) : 0.0;
  out.dv_w = dv;
  out.information = solver.information(dv);
  out.ok = out.tracks_used >= config.min_tracks && dv.allFinite();
  return out;
}

bool velocity_track_residual(const TimedView& anchor, const TimedView& view,
                             const Eigen::Vector3d& dv_w, const Eigen::Vector3d& landmark,
                             double min_depth_m, Eigen::Vector2d* r,
                             Eigen::Matrix<double, 2, 3>* J_dv,
                             Eigen::Matrix<double, 2, 3>* J_landmark) {
  const View a = view_of(anchor);
  const View v = view_of(view);
  if (!(point_in_view(a, v, dv_w, landmark).z() >= min_depth_m)) return false;
  residual_of(a, v, dv_w, landmark, r, J_dv, J_landmark);
  return true;
}

}  // namespace lpvimo

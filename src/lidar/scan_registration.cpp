#include "lpvimo/lidar/scan_registration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "config_check.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/lidar/registration_residuals.hpp"

namespace lpvimo {

RegistrationConfig RegistrationConfig::load(const ConfigReader& reader) {
  RegistrationConfig c;
  reader.get("max_iterations", c.max_iterations);
  reader.get("knn", c.knn);
  reader.get("coarse_neighbor_distance_m", c.coarse_neighbor_distance_m);
  reader.get("neighbor_distance_m", c.neighbor_distance_m);
  reader.get("gate_shrink", c.gate_shrink);
  reader.get("rematch_translation_m", c.rematch_translation_m);
  reader.get("rematch_rotation_rad", c.rematch_rotation_rad);
  reader.get("plane_thickness_m", c.plane_thickness_m);
  reader.get("line_eigen_ratio", c.line_eigen_ratio);
  reader.get("robust_scale_m", c.robust_scale_m);
  reader.get("point_noise_m", c.point_noise_m);
  reader.get("inlier_threshold_m", c.inlier_threshold_m);
  int min_correspondences = static_cast<int>(c.min_correspondences);
  reader.get("min_correspondences", min_correspondences);
  if (min_correspondences < 6) {
    throw ConfigError(reader.where("min_correspondences") + " must be >= 6");
  }
  c.min_correspondences = static_cast<std::size_t>(min_correspondences);
  reader.get("min_inlier_ratio", c.min_inlier_ratio);
  reader.get("max_step_translation_m", c.max_step_translation_m);
  reader.get("max_step_rotation_rad", c.max_step_rotation_rad);
  reader.get("converged_translation_m", c.converged_translation_m);
  reader.get("converged_rotation_rad", c.converged_rotation_rad);
  if (reader.has("degeneracy")) c.degeneracy = DegeneracyConfig::load(reader.section("degeneracy"));
  detail::validate_loaded(reader, c);
  return c;
}

void RegistrationConfig::validate() const {
  if (max_iterations < 1) throw ConfigError("max_iterations must be >= 1");
  if (knn < 3) throw ConfigError("knn must be >= 3 (a plane needs three points)");
  if (!(neighbor_distance_m > 0.0) || !(coarse_neighbor_distance_m >= neighbor_distance_m)) {
    throw ConfigError("neighbor_distance_m must be > 0 and <= coarse_neighbor_distance_m");
  }
  if (!(gate_shrink > 0.0 && gate_shrink <= 1.0))
    throw ConfigError("gate_shrink must be in (0, 1]");
  if (!(plane_thickness_m > 0.0) || !(line_eigen_ratio > 1.0) || !(robust_scale_m > 0.0) ||
      !(point_noise_m > 0.0) || !(inlier_threshold_m > 0.0)) {
    throw ConfigError(
        "plane_thickness_m, robust_scale_m, point_noise_m, inlier_threshold_m must be > 0 and "
        "line_eigen_ratio > 1");
  }
  if (!(min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0)) {
    throw ConfigError("min_inlier_ratio must be in [0, 1]");
  }
  if (!(max_step_translation_m > 0.0) || !(max_step_rotation_rad > 0.0)) {
    throw ConfigError("max_step_translation_m and max_step_rotation_rad must be > 0");
  }
  if (!(rematch_translation_m >= 0.0) || !(rematch_rotation_rad >= 0.0)) {
    throw ConfigError("rematch_translation_m and rematch_rotation_rad must be >= 0");
  }
  if (!(converged_translation_m >= 0.0) || !(converged_rotation_rad >= 0.0)) {
    throw ConfigError("converged_translation_m and converged_rotation_rad must be >= 0");
  }
  degeneracy.validate();
}

const char* to_string(RegistrationStatus status) {
  switch (status) {
    case RegistrationStatus::kOk:
      return "ok";
    case RegistrationStatus::kEmptyMap:
      return "empty local map";
    case RegistrationStatus::kTooFewCorrespondences:
      return "too few correspondences";
    case RegistrationStatus::kLowInlierRatio:
      return "low inlier ratio";
  }
  return "unknown";
}

namespace {

// Matches with the noise of their local fits: the covariance of a plane's unit normal and the
// per-axis variance of a line's direction (both orthogonal to the fitted vector).
struct Correspondences {
  std::vector<PointToPlaneResidual> planes;
  std::vector<Eigen::Matrix3d> plane_normal_cov;
  std::vector<PointToLineResidual> lines;
  std::vector<double> line_direction_var;
  std::size_t size() const { return planes.size() + lines.size(); }
};

// Centroid and covariance eigen-decomposition of the neighbours (eigenvalues ascending).
struct NeighbourShape {
  Eigen::Vector3d centroid;
  Eigen::Vector3d eigenvalues;
  Eigen::Matrix3d eigenvectors;
};

NeighbourShape shape_of(const PointCloud3f& map, const std::vector<int>& idx) {
  NeighbourShape s;
  s.centroid.setZero();
  for (int i : idx) s.centroid += map[i].cast<double>();
  s.centroid /= static_cast<double>(idx.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i : idx) {
    const Eigen::Vector3d d = map[i].cast<double>() - s.centroid;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(C / static_cast<double>(idx.size()));
  s.eigenvalues = eig.eigenvalues();
  s.eigenvectors = eig.eigenvectors();
  return s;
}

// Least-squares fit noise of k neighbours with covariance eigenvalues λ₀ ≤ λ₁ ≤ λ₂ (axes e₀..e₂,
// normalised by k): the point noise is σ² ≈ k·λ₀/(k − 3) (three plane parameters fitted) and the
// slope towards in-plane axis eᵢ has variance σ²/(k·λᵢ) (noise over the spread Σx² = k·λᵢ), so
// Σ_n = λ₀/(k − 3)·(e₁e₁ᵀ/λ₁ + e₂e₂ᵀ/λ₂); a line's direction tilts towards each normal axis with
// variance ≈ ½(λ₀ + λ₁)/((k − 2)·λ₂). The floors keep a perfect (noise-free) fit from claiming
// zero noise and nearly collinear neighbours from dividing by 0.
constexpr double kFitVarianceFloor_m2 = 1e-6;
constexpr double kMaxTiltVariance = 1.0;

Eigen::Matrix3d plane_normal_covariance(const NeighbourShape& s, int k) {
  const double out_of_plane = std::max(s.eigenvalues[0], kFitVarianceFloor_m2) / std::max(k - 3, 1);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i = 1; i < 3; ++i) {
    const double var = std::min(out_of_plane / std::max(s.eigenvalues[i], 1e-12), kMaxTiltVariance);
    C += var * s.eigenvectors.col(i) * s.eigenvectors.col(i).transpose();
  }
  return C;
}

double line_direction_variance(const NeighbourShape& s, int k) {
  const double across =
      std::max(0.5 * (s.eigenvalues[0] + s.eigenvalues[1]), kFitVarianceFloor_m2) /
      std::max(k - 2, 1);
  return std::min(across / std::max(s.eigenvalues[2], 1e-12), kMaxTiltVariance);
}

class Matcher {
 public:
  Matcher(const LocalMap& map, const RegistrationConfig& config) : map_(map), cfg_(config) {}

  // Correspondences of every feature at pose T_m_l with neighbour gate `gate_m`.
  void match(const ScanFeatures& features, const SE3& T_m_l, double gate_m, Correspondences& out) {
    out.planes.clear();
    out.plane_normal_cov.clear();
    out.lines.clear();
    out.line_direction_var.clear();
    const Eigen::Matrix3f R = T_m_l.rotation().cast<float>();
    const Eigen::Vector3f t = T_m_l.translation().cast<float>();
    const float gate2 = static_cast<float>(gate_m * gate_m);
    for (const Eigen::Vector3f& p : features.planes) {
      if (!neighbours(map_.plane_tree(), R * p + t, gate2)) continue;
      const NeighbourShape s = shape_of(map_.planes_m(), idx_);
      const Eigen::Vector3d n = s.eigenvectors.col(0);
      const double d = -n.dot(s.centroid);
      bool flat = true;
      for (int i : idx_)
        flat = flat &&
               std::abs(n.dot(map_.planes_m()[i].cast<double>()) + d) <= cfg_.plane_thickness_m;
      if (flat) {
        out.planes.push_back({p.cast<double>(), n, d});
        out.plane_normal_cov.push_back(plane_normal_covariance(s, cfg_.knn));
      }
    }
    for (const Eigen::Vector3f& p : features.edges) {
      if (!neighbours(map_.edge_tree(), R * p + t, gate2)) continue;
      const NeighbourShape s = shape_of(map_.edges_m(), idx_);
      if (s.eigenvalues[2] > cfg_.line_eigen_ratio * s.eigenvalues[1]) {
        out.lines.push_back({p.cast<double>(), s.centroid, s.eigenvectors.col(2)});
        out.line_direction_var.push_back(line_direction_variance(s, cfg_.knn));
      }
    }
  }

 private:
  bool neighbours(const PointKdTree& tree, const Eigen::Vector3f& q, float gate2) {
    tree.knn(q, cfg_.knn, idx_, sq_dist_, gate2);
    return static_cast<int>(idx_.size()) == cfg_.knn;
  }

  const LocalMap& map_;
  const RegistrationConfig& cfg_;
  std::vector<int> idx_;
  std::vector<float> sq_dist_;
};

// Normal equations of the robustified problem at one pose.
struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();  // Σ wᵢ·Jᵢᵀ·Jᵢ (unit noise)
  Vector6d g = Vector6d::Zero();  // Σ wᵢ·Jᵢᵀ·rᵢ
  double weight_sum = 0.0;
  double weighted_range2 = 0.0;  // Σ wᵢ·|pᵢ|², for the degeneracy length scale
  // Each correspondence's robust weight and Jacobian, reused by the degeneracy analysis.
  struct PlaneRow {
    double w;
    Eigen::Matrix<double, 1, 6> J;
  };
  struct LineRow {
    double w;
    Eigen::Matrix<double, 3, 6> J;
  };
  std::vector<PlaneRow> plane_rows;
  std::vector<LineRow> line_rows;
  std::size_t inliers = 0;
  double plane_inlier_sq_sum = 0.0;
  std::size_t plane_inliers = 0;
};

// Cauchy weight w = 1 / (1 + (r/c)²): IRLS form of ρ(s) = c²·log(1 + s/c²).
double cauchy_weight(double r, double c) { return 1.0 / (1.0 + (r * r) / (c * c)); }

// B = ∂(R·p + t)/∂[δp, δθ] = [I, −R·[p]×] for the boxplus of this file.
Eigen::Matrix<double, 3, 6> point_jacobian(const SE3& T_m_l, const Eigen::Vector3d& p_l) {
  Eigen::Matrix<double, 3, 6> B;
  B << Eigen::Matrix3d::Identity(), -T_m_l.rotation() * skew(p_l);
  return B;
}

NormalEquations linearize(const Correspondences& corr, const SE3& T_m_l, double robust_scale_m,
                          double inlier_threshold_m) {
  NormalEquations ne;
  Eigen::Matrix<double, 1, 6> Jp;
  for (std::size_t k = 0; k < corr.planes.size(); ++k) {
    const PointToPlaneResidual& res = corr.planes[k];
    const double r = res.evaluate(T_m_l, &Jp);
    const double w = cauchy_weight(r, robust_scale_m);
    ne.H.noalias() += w * Jp.transpose() * Jp;
    ne.g.noalias() += w * Jp.transpose() * r;
    ne.weight_sum += w;
    ne.weighted_range2 += w * res.p_l.squaredNorm();
    ne.plane_rows.push_back({w, Jp});
    if (std::abs(r) < inlier_threshold_m) {
      ++ne.inliers;
      ++ne.plane_inliers;
      ne.plane_inlier_sq_sum += r * r;
    }
  }
  Eigen::Matrix<double, 3, 6> Jl;
  for (std::size_t k = 0; k < corr.lines.size(); ++k) {
    const PointToLineResidual& res = corr.lines[k];
    const Eigen::Vector3d r = res.evaluate(T_m_l, &Jl);
    const double w = cauchy_weight(r.norm(), robust_scale_m);
    ne.H.noalias() += w * Jl.transpose() * Jl;
    ne.g.noalias() += w * Jl.transpose() * r;
    ne.weight_sum += w;
    ne.weighted_range2 += w * res.p_l.squaredNorm();
    ne.line_rows.push_back({w, Jl});
    if (r.norm() < inlier_threshold_m) ++ne.inliers;
  }
  return ne;
}

// Spurious information along v. A plane row is J = nᵀ·B; a fit error δn (covariance Σ_n)
// changes it by δnᵀ·B, i.e. E[(ΔJ·v)²] = (Bv)ᵀ·Σ_n·(Bv) of its information along v could be
// noise. A line's two rows eₖᵀ(I − uuᵀ)B change by −(eₖ·δu)·uᵀ·B for a direction error δu,
// i.e. 2·σ_u²·(uᵀBv)². No row can fake more than it contributes, (J·v)², so each term is capped
// there: a row whose fit is poor counts as entirely noise, a well-fitted one barely.
Vector6d spurious_information(const Correspondences& corr, const NormalEquations& ne,
                              const SE3& T_m_l, const Matrix6d& V) {
  Vector6d out = Vector6d::Zero();
  for (std::size_t k = 0; k < corr.planes.size(); ++k) {
    const Eigen::Matrix<double, 3, 6> BV = point_jacobian(T_m_l, corr.planes[k].p_l) * V;
    const Eigen::Matrix<double, 1, 6> JV = ne.plane_rows[k].J * V;
    for (int i = 0; i < 6; ++i) {
      const double noise = BV.col(i).dot(corr.plane_normal_cov[k] * BV.col(i));
      out[i] += ne.plane_rows[k].w * std::min(noise, JV[i] * JV[i]);
    }
  }
  for (std::size_t k = 0; k < corr.lines.size(); ++k) {
    const PointToLineResidual& res = corr.lines[k];
    const Eigen::Matrix<double, 1, 6> uBV =
        res.u_m.transpose() * point_jacobian(T_m_l, res.p_l) * V;
    const Eigen::Matrix<double, 3, 6> JV = ne.line_rows[k].J * V;
    for (int i = 0; i < 6; ++i) {
      const double noise = 2.0 * corr.line_direction_var[k] * uBV[i] * uBV[i];
      out[i] += ne.line_rows[k].w * std::min(noise, JV.col(i).squaredNorm());
    }
  }
  return out;
}

DegeneracyAnalysis analyze(const Correspondences& corr, const NormalEquations& ne, const SE3& T_m_l,
                           const DegeneracyConfig& config) {
  const double length_scale_m = std::sqrt(ne.weighted_range2 / std::max(ne.weight_sum, 1e-12));
  return analyze_degeneracy(ne.H, ne.weight_sum, length_scale_m, config, [&](const Matrix6d& V) {
    return spurious_information(corr, ne, T_m_l, V);
  });
}

SE3 boxplus(const SE3& T, const Vector6d& delta) {
  return SE3(T.quaternion() * quat_exp(delta.tail<3>()), T.translation() + delta.head<3>());
}

// T ⊟ T0 in the tangent of boxplus: [p − p0, Log(R0ᵀ·R)].
Vector6d boxminus(const SE3& T, const SE3& T0) {
  Vector6d d;
  d << T.translation() - T0.translation(), quat_log(T0.quaternion().conjugate() * T.quaternion());
  return d;
}

// The prior's term added to the unit-noise normal equations. The LiDAR cost is
// ½·Σ wᵢ·rᵢ²/σ², the prior's ½·eᵀ·Λ·e with e = T ⊟ T_prior (∂e/∂δ ≈ I for the small
// differences met here), so in the unit-noise scaling it adds σ²·Λ to H and σ²·Λ·e to g.
void add_prior(const RegistrationPrior& prior, const SE3& T, double point_noise_m,
               NormalEquations& ne) {
  const Matrix6d Lambda = point_noise_m * point_noise_m * prior.information;
  ne.H += Lambda;
  ne.g += Lambda * boxminus(T, prior.T_m_l);
}

// Gauss-Newton step with a tiny Levenberg damping (keeps H invertible in degenerate scenes; the
// degenerate components are then removed by solution remapping unless a prior regularises the
// problem) and a per-iteration clamp.
Vector6d solve_step(const NormalEquations& ne, const Matrix6d& projector,
                    const RegistrationConfig& cfg) {
  Matrix6d A = ne.H;
  A.diagonal() += Vector6d::Constant(1e-9 * std::max(ne.H.trace(), 1e-9));
  Vector6d delta = projector * A.ldlt().solve(-ne.g);
  const double dp = delta.head<3>().norm(), dth = delta.tail<3>().norm();
  const double scale = std::min({1.0, cfg.max_step_translation_m / std::max(dp, 1e-12),
                                 cfg.max_step_rotation_rad / std::max(dth, 1e-12)});
  return delta * scale;
}

// −H⁺·g: the minimum of the quadratic model ½δᵀHδ + gᵀδ. g = Σ wᵢJᵢᵀrᵢ lies in the range of
// H = Σ wᵢJᵢᵀJᵢ, so directions without information (eigenvalues ≈ 0) carry no step.
Vector6d quadratic_minimum(const Matrix6d& H, const Vector6d& g) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H);
  const double floor = 1e-12 * std::max(eig.eigenvalues().maxCoeff(), 1e-12);
  Vector6d inv = Vector6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (eig.eigenvalues()[i] > floor) inv[i] = 1.0 / eig.eigenvalues()[i];
  }
  return -(eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * g);
}

}  // namespace

RegistrationResult register_scan(const ScanFeatures& features, const LocalMap& map,
                                 const SE3& T_m_l_guess, const RegistrationConfig& config,
                                 const RegistrationPrior* prior) {
  if (!T_m_l_guess.all_finite()) {
    throw InputError("register_scan: the initial guess T_m_l is not finite");
  }
  RegistrationResult result;
  result.T_m_l = T_m_l_guess;
  result.measurement_T_m_l = T_m_l_guess;
  if (map.planes_m().empty() && map.edges_m().empty()) {
    result.status = RegistrationStatus::kEmptyMap;
    result.message = "the local map holds no points";
    return result;
  }
  Matcher matcher(map, config);
  Correspondences corr;
  SE3 T = T_m_l_guess;
  double gate_m = config.coarse_neighbor_distance_m;
  double matched_gate_m = -1.0;
  double moved_m = 0.0, moved_rad = 0.0;  // since the last correspondence search
  for (int iter = 0; iter < config.max_iterations; ++iter) {
    if (gate_m != matched_gate_m || moved_m > config.rematch_translation_m ||
        moved_rad > config.rematch_rotation_rad) {
      matcher.match(features, T, gate_m, corr);
      ++result.correspondence_searches;
      matched_gate_m = gate_m;
      moved_m = moved_rad = 0.0;
    }
    if (corr.size() < config.min_correspondences) {
      result.status = RegistrationStatus::kTooFewCorrespondences;
      result.message = std::to_string(corr.size()) + " correspondences at iteration " +
                       std::to_string(iter) + ", need " +
                       std::to_string(config.min_correspondences);
      result.iterations = iter;
      return result;
    }
    // The robust scale follows the gate: wide while the matches are coarse, tight at the end.
    const double robust_m = config.robust_scale_m * gate_m / config.neighbor_distance_m;
    NormalEquations ne = linearize(corr, T, robust_m, config.inlier_threshold_m);
    const Matrix6d projector = analyze(corr, ne, T, config.degeneracy).projector;
    Vector6d delta;
    if (prior) {
      // Degenerate directions carry no trustworthy LiDAR information: the scan's normal
      // equations are restricted to the constrained subspace (δ = P·δ': H → PᵀHP, g → Pᵀg) and
      // the prior alone decides along the rest.
      ne.H = projector.transpose() * ne.H * projector;
      ne.g = projector.transpose() * ne.g;
      add_prior(*prior, T, config.point_noise_m, ne);
      delta = solve_step(ne, Matrix6d::Identity(), config);
    } else {
      delta = solve_step(ne, projector, config);
    }
    T = boxplus(T, delta);
    moved_m += delta.head<3>().norm();
    moved_rad += delta.tail<3>().norm();
    result.iterations = iter + 1;
    const bool fine = gate_m <= config.neighbor_distance_m;
    gate_m = std::max(config.neighbor_distance_m, gate_m * config.gate_shrink);
    if (fine && delta.head<3>().norm() < config.converged_translation_m &&
        delta.tail<3>().norm() < config.converged_rotation_rad) {
      result.converged = true;
      break;
    }
  }
  // The final Hessian from the last correspondences, evaluated at the final pose.
  const NormalEquations ne = linearize(corr, T, config.robust_scale_m, config.inlier_threshold_m);
  result.T_m_l = T;
  result.plane_correspondences = corr.planes.size();
  result.edge_correspondences = corr.lines.size();
  result.inliers = ne.inliers;
  result.fitness_rms_m =
      ne.plane_inliers > 0 ? std::sqrt(ne.plane_inlier_sq_sum / ne.plane_inliers) : 0.0;
  result.degeneracy = analyze(corr, ne, T, config.degeneracy);
  const double inv_var = 1.0 / (config.point_noise_m * config.point_noise_m);
  result.information_unreduced = ne.H * inv_var;
  result.information = reduce_information(result.information_unreduced, result.degeneracy);
  result.measurement_T_m_l = T;
  if (prior) {
    // The LiDAR-only minimum within the constrained subspace; along degenerate directions the
    // measurement stays at T (there its reduced information is nearly zero).
    const Matrix6d& P = result.degeneracy.projector;
    result.measurement_T_m_l =
        boxplus(T, P * quadratic_minimum(P.transpose() * ne.H * P, P.transpose() * ne.g));
  }
  const std::size_t num_features = features.planes.size() + features.edges.size();
  if (static_cast<double>(ne.inliers) < config.min_inlier_ratio * num_features) {
    // A failure returns the guess (the header's contract), with no information.
    result.status = RegistrationStatus::kLowInlierRatio;
    result.message =
        std::to_string(ne.inliers) + " inliers of " + std::to_string(num_features) + " features";
    result.T_m_l = result.measurement_T_m_l = T_m_l_guess;
    result.information.setZero();
    result.information_unreduced.setZero();
    return result;
  }
  result.status = RegistrationStatus::kOk;
  return result;
}

}  // namespace lpvimo

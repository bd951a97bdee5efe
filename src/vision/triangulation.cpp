#include "lpvimo/vision/triangulation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

// A view with its world-to-camera transform precomputed.
struct CameraView {
  Eigen::Matrix3d R_cw;
  Eigen::Vector3d t_cw, centre_w, ray_c;
  Eigen::Vector2d xy;
};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

void validate(const std::vector<BearingView>& views, const TriangulationConfig& c) {
  for (const BearingView& v : views) {
    if (!v.xy.allFinite() || !v.T_w_c.translation().allFinite() ||
        !v.T_w_c.quaternion().coeffs().allFinite()) {
      throw InputError("triangulate: non-finite view (pose or normalized point)");
    }
  }
  if (!(c.min_parallax_rad >= 0.0) || !(c.min_depth_m > 0.0) || !(c.max_depth_m > c.min_depth_m) ||
      !(c.max_error_rad > 0.0) || c.gauss_newton_iterations < 0) {
    throw InputError(
        "triangulate: config needs min_parallax_rad >= 0, 0 < min_depth_m < max_depth_m, "
        "max_error_rad > 0 and gauss_newton_iterations >= 0");
  }
}

}  // namespace

double parallax_rad(const Eigen::Vector3d& p_w, const std::vector<BearingView>& views) {
  double best = 0.0;
  for (const BearingView& v : views) {
    best = std::max(
        best, angle_between(views.front().T_w_c.translation() - p_w, v.T_w_c.translation() - p_w));
  }
  return best;
}

const char* to_string(TriangulationStatus status) {
  switch (status) {
    case TriangulationStatus::kOk:
      return "ok";
    case TriangulationStatus::kTooFewViews:
      return "fewer than two views";
    case TriangulationStatus::kDegenerate:
      return "degenerate (parallel rays)";
    case TriangulationStatus::kLowParallax:
      return "parallax too low";
    case TriangulationStatus::kBehindCamera:
      return "behind or too close to a camera";
    case TriangulationStatus::kTooFar:
      return "farther than max_depth_m";
    case TriangulationStatus::kLargeError:
      return "reprojection error too large";
  }
  return "unknown";
}

Triangulation triangulate(const std::vector<BearingView>& views,
                          const TriangulationConfig& config) {
  validate(views, config);
  Triangulation out;
  if (views.size() < 2) return out;

  std::vector<CameraView> cams;
  cams.reserve(views.size());
  for (const BearingView& v : views) {
    const SE3 T_c_w = v.T_w_c.inverse();
    cams.push_back({T_c_w.rotation(), T_c_w.translation(), v.T_w_c.translation(),
                    Eigen::Vector3d(v.xy.x(), v.xy.y(), 1.0), v.xy});
  }

  // The point closest to all rays: Σ_k (I − b_k b_kᵀ)(p − c_k) = 0 with b_k the unit ray in the
  // world. (A DLT weights each view's algebraic error by the point's depth in it; its smallest
  // singular vector can end at a camera centre when the rays do not meet well.)
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const CameraView& c : cams) {
    const Eigen::Vector3d b = (c.R_cw.transpose() * c.ray_c).normalized();
    const Eigen::Matrix3d N = Eigen::Matrix3d::Identity() - b * b.transpose();
    M += N;
    v += N * c.centre_w;
  }
  // All rays parallel leave M singular along them: the point is at infinity.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(2))) {
    out.status = TriangulationStatus::kDegenerate;
    return out;
  }
  Eigen::Vector3d p =
      eig.eigenvectors() * (eig.eigenvectors().transpose() * v).cwiseQuotient(eig.eigenvalues());

  // Gauss-Newton on the normalized-plane error (the start minimizes distances in 3-D).
  for (int it = 0; it < config.gauss_newton_iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    bool in_front = true;
    for (const CameraView& c : cams) {
      const Eigen::Vector3d P = c.R_cw * p + c.t_cw;
      if (!(P.z() > 0.0)) {
        in_front = false;
        break;
      }
      Eigen::Matrix<double, 2, 3> J_proj;
      J_proj << 1.0 / P.z(), 0.0, -P.x() / (P.z() * P.z()), 0.0, 1.0 / P.z(),
          -P.y() / (P.z() * P.z());
      const Eigen::Matrix<double, 2, 3> J = J_proj * c.R_cw;
      const Eigen::Vector2d r = P.head<2>() / P.z() - c.xy;
      H += J.transpose() * J;
      g += J.transpose() * r;
    }
    if (!in_front) break;  // the checks below report it
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::Vector3d step = ldlt.solve(-g);
    if (!step.allFinite()) break;
    p += step;
    if (step.norm() < 1e-12 * (1.0 + p.norm())) break;
  }
  out.p_w = p;

  out.anchor_depth_m = (cams.front().R_cw * p + cams.front().t_cw).z();
  double min_depth_m = std::numeric_limits<double>::infinity();
  for (const CameraView& c : cams) {
    const Eigen::Vector3d P = c.R_cw * p + c.t_cw;
    min_depth_m = std::min(min_depth_m, P.z());
    out.max_error_rad = std::max(out.max_error_rad, angle_between(P, c.ray_c));
  }
  out.parallax_rad = parallax_rad(p, views);
  // Low parallax first: rays from (nearly) one centre put the point anywhere on them, also
  // behind the cameras.
  if (out.parallax_rad < config.min_parallax_rad) {
    out.status = TriangulationStatus::kLowParallax;
  } else if (!(min_depth_m >= config.min_depth_m)) {
    out.status = TriangulationStatus::kBehindCamera;
  } else if (out.anchor_depth_m > config.max_depth_m) {
    out.status = TriangulationStatus::kTooFar;
  } else if (out.max_error_rad > config.max_error_rad) {
    out.status = TriangulationStatus::kLargeError;
  } else {
    out.status = TriangulationStatus::kOk;
  }
  return out;
}

}  // namespace lpvimo
